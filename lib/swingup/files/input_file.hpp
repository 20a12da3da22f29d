#pragma once
// Every file the program reads is opened here (docs/architecture.md, 'Rules the code
// keeps'): a regular file only, opened without blocking, so that a device (/dev/zero), a
// FIFO without a writer, a socket or a directory is refused before a byte is read, and no
// larger than its reader's bound, so that a multi-GB (or sparse) file is refused by its size.
#include <cstddef>
#include <string>

namespace swingup {

/// A whole file read into memory (a config, a nominal, a params or bench JSON, a summary).
inline constexpr std::size_t kMaxInputBytes = std::size_t{256} << 20;
/// A file read as a stream (rows, journals, gzip'd logs): its size on disk.
inline constexpr std::size_t kMaxStreamBytes = std::size_t{16} << 30;
/// One line of a JSON Lines file (a gzip'd file read whole is bounded by kMaxInputBytes once inflated).
inline constexpr std::size_t kMaxLineBytes = std::size_t{16} << 20;

/// An open, blocking, close-on-exec descriptor of the regular file `path` of at most
/// max_bytes; std::runtime_error naming the path, what it is and the bound otherwise.
int open_input_file(const std::string& path, std::size_t max_bytes);

/// "N MiB" for messages.
std::string describe_bytes(std::size_t n);

}  // namespace swingup
