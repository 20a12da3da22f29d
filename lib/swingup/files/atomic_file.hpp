#pragma once
// Results are written atomically: to a temporary file in the same directory, flushed
// to disk, then renamed over the destination. A reader never sees half a file, and a
// crash leaves the previous version (or none) in place.
#include <cstddef>
#include <string>

#include "swingup/files/input_file.hpp"

namespace swingup {

/// Throws std::runtime_error naming the path on failure (the temporary is removed).
void write_file_atomically(const std::string& path, const std::string& content);

/// The same, written piece by piece: PATH.tmp.XXXXXX (a new file of its own) is filled by write() and renamed over
/// PATH by commit(); destroyed uncommitted (an exception), it removes the temporary.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  void write(const std::string& data);  ///< throws std::runtime_error naming the path
  void commit();                        ///< fsync, close, rename; throws likewise

 private:
  void fail(const std::string& what, int err);
  std::string path_, tmp_;
  int fd_ = -1;
  bool committed_ = false;
};

/// Reads a whole regular file of at most max_bytes (input_file.hpp); throws
/// std::runtime_error naming the path if it cannot, or if it is not one.
std::string read_file(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

}  // namespace swingup
