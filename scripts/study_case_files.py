"""What a study keeps of each finished condition: scripts/collect-cases.py copies these from a sweep's
case folder into the repository, scripts/restore-cases.py copies them back. One list, so that what is
collected is what is restored. Each entry: (path in SWEEP_DIR/cases/NAME/, name in RESULTS_DIR/NAME/)."""

CASE_FILES = [
    ("summary.json", "summary.json"),  # required: the run's results and its build
    ("analysis/analysis.json", "analysis.json"),  # required: the analysis' results
    ("log.txt", "log.txt"),
    ("analysis/average_forces.csv", "average_forces.csv"),  # the report's average-force figures read it
    # the lean copy of the last particle snapshot that collect-cases.py writes for the conditions of Fig. 26
    # (src/report/report_frontview.py: LEAN_PARTICLES_FILE, LEAN_SECTION_FILE)
    ("front_particles.csv.gz", "front_particles.csv.gz"),
    ("front_ring_section.csv", "front_ring_section.csv"),
]
