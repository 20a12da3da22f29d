#pragma once
// gzip files (RFC 1952, zlib's deflate): a sweep's final rows, trials.jsonl.gz, are
// written so (docs/cli.md, 'swingup sweep'), a quarter of their plain size; the journal a run
// appends to stays plain. Readers take either: zlib reads a plain file as it is.
#include <memory>
#include <string>

#include "swingup/files/atomic_file.hpp"

namespace swingup {

/// A gzip file written atomically piece by piece (AtomicFileWriter underneath): the
/// same bytes in give the same file out, whatever the pieces (no time stamp, no name).
class GzipFileWriter {
 public:
  explicit GzipFileWriter(const std::string& path, int level = 6);
  ~GzipFileWriter();
  GzipFileWriter(const GzipFileWriter&) = delete;
  GzipFileWriter& operator=(const GzipFileWriter&) = delete;
  void write(const std::string& data);  ///< throws std::runtime_error naming the path
  void commit();                        ///< ends the stream, then as AtomicFileWriter::commit

 private:
  struct Stream;
  void deflate_into(const std::string& data, int flush);
  std::string path_;
  AtomicFileWriter out_;
  std::unique_ptr<Stream> z_;
};

/// Reads a file, gzip or plain, a block at a time: next() fills `block` with the next
/// bytes of its (decompressed) content and returns false at the end. Throws
/// std::runtime_error naming the path if it cannot be opened or read, and on a gzip
/// stream that is cut short or corrupt.
class GzipReader {
 public:
  explicit GzipReader(const std::string& path);
  ~GzipReader();
  GzipReader(const GzipReader&) = delete;
  GzipReader& operator=(const GzipReader&) = delete;
  bool next(std::string& block);

 private:
  std::string path_;
  void* file_ = nullptr;  // gzFile
};

/// The whole (decompressed) content of a gzip or plain file; errors as GzipReader's.
std::string read_maybe_gzip(const std::string& path);

}  // namespace swingup
