#pragma once
// Results are written atomically: to a temporary file in the same directory, flushed
// to disk, then renamed over the destination. A reader never sees half a file, and a
// crash leaves the previous version (or none) in place.
#include <string>

namespace swingup {

/// Throws std::runtime_error naming the path on failure (the temporary is removed).
void write_file_atomically(const std::string& path, const std::string& content);

/// Reads a whole file; throws std::runtime_error naming the path if it cannot.
std::string read_file(const std::string& path);

}  // namespace swingup
