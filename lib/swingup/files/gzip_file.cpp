#include "swingup/files/gzip_file.hpp"

#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "swingup/files/input_file.hpp"

namespace swingup {

struct GzipFileWriter::Stream {
  z_stream s{};
};

GzipFileWriter::GzipFileWriter(const std::string& path, int level)
    : path_(path), out_(path), z_(std::make_unique<Stream>()) {
  // windowBits 15 + 16: a gzip wrapper; deflateInit2's header has no time stamp or name.
  if (deflateInit2(&z_->s, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("cannot write " + path + ": zlib could not start a gzip stream");
}

GzipFileWriter::~GzipFileWriter() { deflateEnd(&z_->s); }

void GzipFileWriter::deflate_into(const std::string& data, int flush) {
  z_->s.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z_->s.avail_in = static_cast<uInt>(data.size());
  std::string chunk(1 << 16, '\0');
  int rc;
  do {
    z_->s.next_out = reinterpret_cast<Bytef*>(chunk.data());
    z_->s.avail_out = static_cast<uInt>(chunk.size());
    rc = deflate(&z_->s, flush);
    if (rc == Z_STREAM_ERROR) throw std::runtime_error("cannot write " + path_ + ": zlib's deflate failed");
    out_.write(chunk.substr(0, chunk.size() - z_->s.avail_out));
  } while (z_->s.avail_out == 0 || (flush == Z_FINISH && rc != Z_STREAM_END));
}

void GzipFileWriter::write(const std::string& data) {
  for (size_t at = 0; at < data.size(); at += 1u << 30)  // avail_in is 32 bits
    deflate_into(data.substr(at, 1u << 30), Z_NO_FLUSH);
}

void GzipFileWriter::commit() {
  deflate_into(std::string(), Z_FINISH);
  out_.commit();
}

GzipReader::GzipReader(const std::string& path) : path_(path) {
  const int fd = open_input_file(path, kMaxStreamBytes);  // a regular file only, bounded
  errno = 0;
  file_ = gzdopen(fd, "rb");
  if (!file_) {
    ::close(fd);
    throw std::runtime_error("cannot read " + path + ": " + (errno ? std::strerror(errno) : "zlib could not open it"));
  }
  gzbuffer(static_cast<gzFile>(file_), 1 << 17);
}

GzipReader::~GzipReader() {
  if (file_) gzclose_r(static_cast<gzFile>(file_));
}

bool GzipReader::next(std::string& block) {
  block.resize(1 << 17);
  const int n = gzread(static_cast<gzFile>(file_), block.data(), static_cast<unsigned>(block.size()));
  int err = Z_OK;
  const char* msg = gzerror(static_cast<gzFile>(file_), &err);
  if (n < 0 || (err != Z_OK && err != Z_BUF_ERROR)) throw std::runtime_error("cannot read " + path_ + ": " + msg);
  // Z_BUF_ERROR after the last bytes: the gzip stream ends before its trailer.
  if (n == 0 && err == Z_BUF_ERROR)
    throw std::runtime_error("cannot read " + path_ + ": the gzip stream is cut short (" + msg + ")");
  block.resize(static_cast<size_t>(n));
  return n > 0;
}

std::string read_maybe_gzip(const std::string& path) {
  GzipReader in(path);
  std::string all, block;
  while (in.next(block)) {
    all += block;
    if (all.size() > kMaxInputBytes)  // a small file may inflate to any size
      throw std::runtime_error("cannot read " + path + ": it holds more than " + describe_bytes(kMaxInputBytes) + " once decompressed; allowed: at most that");
  }
  return all;
}

}  // namespace swingup
