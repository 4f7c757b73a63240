#include "clients/expert/web/access_token.h"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace arl {

bool isLoopback(const std::string& host) {
  if (host == "localhost" || host == "::1" || host == "[::1]") return true;
  // 127.0.0.0/8 as a numeric address only: a host name that merely begins with "127."
  // ("127.example.org") resolves wherever its DNS says, and the page would be open there.
  in_addr a{};
  return inet_pton(AF_INET, host.c_str(), &a) == 1 && (ntohl(a.s_addr) >> 24) == 127;
}

std::string readTokenFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--token-file '" + path + "': cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  std::string t = s.str();
  const auto a = t.find_first_not_of(" \t\r\n");
  t = a == std::string::npos ? "" : t.substr(a, t.find_last_not_of(" \t\r\n") - a + 1);
  if (t.size() < 16) {
    throw std::invalid_argument("--token-file '" + path +
                                "': the token must have at least 16 characters");
  }
  if (t.find_first_of(" \t\r\n;,\"") != std::string::npos) {
    throw std::invalid_argument("--token-file '" + path +
                                "': the token must not contain spaces, ';', ',' or quotes");
  }
  return t;
}

bool sameSecret(const std::string& a, const std::string& b) {
  // Every byte of the longer string is looked at, whatever the first difference.
  const std::size_t n = std::max(a.size(), b.size());
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

}  // namespace arl
