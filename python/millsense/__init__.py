"""Read millsense's run, sweep and comparison folders from Python.

    import millsense                      # PYTHONPATH=python (from the repository root)
    run = millsense.read_run("runs/c75-j30")
    run.summary["p_dem_mill_w"]           # summary.json, a dict
    f = run.average_forces                # analysis/average_forces.csv, a Table
    f["theta_deg"], f["FN_FF"]            # numpy arrays by column name

Tables read the files as millsense writes them ('#' comment lines first,
then the header); `Table.to_pandas()` gives a DataFrame when pandas is
installed (Debian: python3-pandas). Only numpy is required.
"""

from .readers import Compare, Run, Sweep, Table, read_compare, read_csv, read_run, read_sweep

__all__ = ["Compare", "Run", "Sweep", "Table", "read_compare", "read_csv", "read_run", "read_sweep"]
