// The rating page's access token: bound to loopback the page is open to this machine only;
// bound elsewhere it requires a token (read from a file, so that it is not in `ps` or the shell
// history), compared in constant time so that its bytes cannot be found by timing.
#pragma once

#include <string>

namespace arl {

// True for addresses that only this machine can reach (127.0.0.0/8 as a numeric address, ::1,
// localhost); false for any other host name, even one that begins with "127.".
bool isLoopback(const std::string& host);
// The token in `path` (surrounding whitespace removed); throws std::invalid_argument naming the
// problem (unreadable, or shorter than 16 characters).
std::string readTokenFile(const std::string& path);
// a == b, in a time that depends on the lengths only.
bool sameSecret(const std::string& a, const std::string& b);

}  // namespace arl
