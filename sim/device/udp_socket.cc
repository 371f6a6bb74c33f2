#include "sim/device/udp_socket.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>

namespace hapnav::sim {

UdpPeer UdpSocket::Peer(const std::string& host, int port) {
  if (port < 0 || port > 65535) {
    throw std::invalid_argument("UDP port " + std::to_string(port) + " is not in [0, 65535]");
  }
  UdpPeer peer;
  peer.address.sin_family = AF_INET;
  peer.address.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &peer.address.sin_addr) != 1) {
    throw std::invalid_argument("\"" + host + "\" is not an IPv4 address (such as 127.0.0.1)");
  }
  return peer;
}

UdpSocket::UdpSocket(const std::string& host, int port) {
  const UdpPeer local = Peer(host, port);
  const std::string where = host + ":" + std::to_string(port);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "cannot open a UDP socket for " + where);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local.address), sizeof(local.address)) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::system_error(e, std::generic_category(), "cannot bind UDP " + where);
  }
  sockaddr_in bound{};
  socklen_t length = sizeof(bound);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &length);
  port_ = ntohs(bound.sin_port);
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

long UdpSocket::Receive(std::span<char> buffer, UdpPeer& from) noexcept {
  socklen_t length = sizeof(from.address);
  // MSG_TRUNC: Linux returns the datagram's real length, so an oversize one is seen as such.
  const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT | MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&from.address), &length);
  if (n >= 0) return static_cast<long>(n);
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return -1;
  last_errno_ = errno;
  return -2;
}

bool UdpSocket::Send(std::span<const char> bytes, const UdpPeer& to) noexcept {
  const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&to.address), sizeof(to.address));
  if (n == static_cast<ssize_t>(bytes.size())) return true;
  last_errno_ = n < 0 ? errno : EMSGSIZE;
  return false;
}

}  // namespace hapnav::sim
