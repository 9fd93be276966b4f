// `softpath view --serve`: viewer.html on 127.0.0.1, for browsers that refuse file:// pages.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "core/Error.h"
#include "experiments/Viewer.h"
#include "experiments/ViewerInternal.h"

namespace softpath::experiments {

namespace fs = std::filesystem;
using core::InputError;
using viewer_detail::readFile;

namespace {

void sendAll(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = send(fd, s.data() + off, s.size() - off, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    off += static_cast<std::size_t>(n);
  }
}

void answer(int fd, const fs::path& file) {
  std::string req;
  char buf[4096];
  while (req.find("\r\n\r\n") == std::string::npos && req.size() < 16384) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 2000) <= 0) return;
    const ssize_t n = recv(fd, buf, sizeof buf, 0);
    if (n <= 0) return;
    req.append(buf, static_cast<std::size_t>(n));
  }
  std::istringstream rs(req);
  std::string method, target;
  rs >> method >> target;
  // Not "/" + string: GCC 12 warns (-Wrestrict) on that form here, wrongly.
  const std::string name = std::string("/").append(file.filename().string());
  auto respond = [&](const char* status, const char* type, const std::string& body, bool head) {
    sendAll(fd, std::string("HTTP/1.1 ") + status + "\r\nContent-Type: " + type +
                    "\r\nContent-Length: " + std::to_string(body.size()) +
                    "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n" +
                    (head ? std::string() : body));
  };
  const bool head = method == "HEAD";
  if (method != "GET" && !head)
    return respond("405 Method Not Allowed", "text/plain", "GET only\n", false);
  const std::string path = target.substr(0, target.find('?'));
  if (path != "/" && path != name)
    return respond("404 Not Found", "text/plain", "not found: " + path + "\n", head);
  std::string body;
  try {
    body = readFile(file);
  } catch (const InputError& e) {
    return respond("500 Internal Server Error", "text/plain", std::string(e.what()) + "\n", head);
  }
  respond("200 OK", "text/html; charset=utf-8", body, head);
}

}  // namespace

void serveFile(const fs::path& file, int port, const std::atomic<bool>* stop) {
  if (port < 0 || port > 65535)
    throw InputError("--port " + std::to_string(port) + ": must be in [0, 65535]");
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || listen(fd, 16) != 0) {
    const std::string why = std::strerror(errno);
    close(fd);
    throw InputError("--port " + std::to_string(port) + ": cannot listen on 127.0.0.1: " + why);
  }
  socklen_t len = sizeof addr;
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  std::printf("serving %s on http://127.0.0.1:%d/%s (Ctrl-C to stop)\n", file.string().c_str(),
              ntohs(addr.sin_port), file.filename().string().c_str());
  std::fflush(stdout);
  while (!(stop && stop->load())) {
    pollfd p{fd, POLLIN, 0};
    const int r = poll(&p, 1, 250);
    if (r <= 0) continue;  // timeout, or EINTR from Ctrl-C: look at *stop again
    const int c = accept4(fd, nullptr, nullptr, SOCK_CLOEXEC);
    if (c < 0) continue;
    answer(c, file);
    close(c);
  }
  close(fd);
}

}  // namespace softpath::experiments
