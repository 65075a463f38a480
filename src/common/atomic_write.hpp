#pragma once
// Atomic file replacement, shared by every writer (io's run folders and the
// analysis' outputs): the content goes to PATH.tmp.<pid>, is fsynced, and is
// renamed over PATH. A reader (or a run after a power cut) sees the old file
// or the new one, never a part; two processes never share a temporary.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include "common/error.hpp"

namespace ms {

inline void write_file_atomic(const std::string& path, std::string_view content) {
    const std::string tmp = fmt::format("{}.tmp.{}", path, static_cast<long>(::getpid()));
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw Error(fmt::format("{}: cannot create: {}", tmp, std::strerror(errno)));
    std::size_t done = 0;
    while (done < content.size()) {
        const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int err = errno;
            ::close(fd);
            ::unlink(tmp.c_str());
            throw Error(fmt::format("{}: write failed: {}", tmp, std::strerror(err)));
        }
        done += static_cast<std::size_t>(n);
    }
    // fsync before rename: after a power cut the new name must not point at
    // an empty file. A failed fsync or close (a full disk, a lost NFS server)
    // means the content may not be there: the old file is kept, not replaced
    // by a short one.
    if (::fsync(fd) != 0) {
        const int err = errno;
        ::close(fd);
        ::unlink(tmp.c_str());
        throw Error(fmt::format("{}: cannot be written to disk (fsync: {}); {} is left as it was", tmp,
                                std::strerror(err), path));
    }
    if (::close(fd) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        throw Error(fmt::format("{}: cannot be written to disk (close: {}); {} is left as it was", tmp,
                                std::strerror(err), path));
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        throw Error(fmt::format("{}: cannot rename into place: {}", path, std::strerror(err)));
    }
    // the rename itself is an entry of the folder: sync the folder so that the
    // new name survives a power cut (best effort: some file systems refuse to
    // open a folder for this, and the content is already safe)
    const std::string::size_type slash = path.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
    if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
}

} // namespace ms
