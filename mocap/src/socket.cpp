#include "swarm/mocap/socket.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

namespace swarm::mocap {

void UniqueFd::reset(int fd) {
  // close() releases the descriptor even when it reports an error (Linux): never retried.
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

SendResult SendAvailable(const UniqueFd& fd, std::span<const std::uint8_t> bytes) {
  SendResult r;
  while (r.sent < bytes.size()) {
    const ssize_t n = ::send(fd.get(), bytes.data() + r.sent, bytes.size() - r.sent, MSG_NOSIGNAL);
    if (n >= 0) {
      r.sent += static_cast<std::size_t>(n);
      continue;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) r.error = errno;
    break;
  }
  return r;
}

}  // namespace swarm::mocap
