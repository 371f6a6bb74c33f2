#pragma once
// A non-blocking IPv4 UDP socket for the bridge (POSIX sockets). Receive and Send make one system
// call each and allocate nothing; only the constructor throws.

#include <netinet/in.h>

#include <cstddef>
#include <span>
#include <string>

namespace hapnav::sim {

/// One datagram's sender.
struct UdpPeer {
  sockaddr_in address{};
  bool operator==(const UdpPeer& other) const noexcept {
    return address.sin_addr.s_addr == other.address.sin_addr.s_addr && address.sin_port == other.address.sin_port;
  }
};

class UdpSocket {
 public:
  /// Binds to `host` (a dotted IPv4 address, e.g. 127.0.0.1 or 0.0.0.0) and `port` (0: a free one).
  /// Throws std::invalid_argument for a host that is not an IPv4 address or a port outside
  /// [0, 65535], std::system_error naming host:port when the socket cannot be made or bound (the
  /// port in use, no permission).
  UdpSocket(const std::string& host, int port);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// One waiting datagram into `buffer`: its full length (more than buffer.size() when it was
  /// truncated), −1 when none is waiting, −2 on a socket error (errno kept in last_errno()).
  long Receive(std::span<char> buffer, UdpPeer& from) noexcept;
  /// Sends `bytes` to `to`; false on failure (errno in last_errno()).
  bool Send(std::span<const char> bytes, const UdpPeer& to) noexcept;

  int port() const noexcept { return port_; }  ///< the bound port
  int last_errno() const noexcept { return last_errno_; }
  int fd() const noexcept { return fd_; }

  /// An address to send to: host (dotted IPv4) and port. Throws std::invalid_argument.
  static UdpPeer Peer(const std::string& host, int port);

 private:
  int fd_ = -1;
  int port_ = 0;
  int last_errno_ = 0;
};

}  // namespace hapnav::sim
