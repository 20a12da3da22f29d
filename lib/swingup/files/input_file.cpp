#include "swingup/files/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace swingup {

std::string describe_bytes(std::size_t n) {
  return n >= (std::size_t{1} << 30) ? std::to_string(n >> 30) + " GiB" : std::to_string(n >> 20) + " MiB";
}

int open_input_file(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO that has no writer must not wait for one.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  struct stat st {};
  const auto refuse = [&](const std::string& why) {
    ::close(fd);
    throw std::runtime_error("cannot read " + path + ": " + why);
  };
  if (::fstat(fd, &st) != 0) refuse(std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    refuse(std::string("it is ") + (S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO" : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device" : "not a regular file") +
           "; allowed: a regular file");
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    refuse("it is " + std::to_string(st.st_size) + " bytes; allowed: at most " + describe_bytes(max_bytes) + " for this input");
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) refuse(std::strerror(errno));
  return fd;
}

}  // namespace swingup
