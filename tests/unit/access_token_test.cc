// Guards the rating page's access token (clients/expert/web/access_token.h): which bind addresses
// count as loopback (the page then needs no token), the token file's rules (surrounding
// whitespace removed; fewer than 16 characters, separators or an unreadable file refused with a
// message naming the problem), and the comparison of a presented token with the secret.
#include "clients/expert/web/access_token.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace arl {
namespace {

TEST(AccessTokenLoopbackTest, OnlyAddressesThisMachineAloneReaches) {
  for (const char* host :
       {"127.0.0.1", "127.0.0.2", "127.255.255.254", "::1", "[::1]", "localhost"}) {
    EXPECT_TRUE(isLoopback(host)) << host;
  }
  for (const char* host :
       {"0.0.0.0", "10.0.0.1", "10.127.0.1", "192.168.1.127", "128.0.0.1", "::", "", "example.org",
        "localhost.example.org", "127.example.org", "127.0.0.1.example.org"}) {
    EXPECT_FALSE(isLoopback(host)) << host;
  }
}

class TokenFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("arl-token-test-" + std::to_string(getpid()) + "-" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name()))
                .string();
  }
  void TearDown() override { std::filesystem::remove(path_); }
  const std::string& write(const std::string& content) {
    std::ofstream(path_) << content;
    return path_;
  }
  // The message readTokenFile refuses the file with ("" if it accepts it).
  std::string refusal(const std::string& path) {
    try {
      readTokenFile(path);
      return "";
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
  }
  std::string path_;
};

TEST_F(TokenFileTest, SurroundingWhitespaceIsNotPartOfTheToken) {
  EXPECT_EQ(readTokenFile(write("0123456789abcdef\n")), "0123456789abcdef");
  EXPECT_EQ(readTokenFile(write("  \t0123456789abcdefXY \r\n\n")), "0123456789abcdefXY");
  EXPECT_EQ(readTokenFile(write("0123456789abcdef")), "0123456789abcdef");
}

TEST_F(TokenFileTest, SixteenCharactersAtLeast) {
  EXPECT_EQ(readTokenFile(write(std::string(16, 'k'))), std::string(16, 'k'));
  const std::string short_one = refusal(write(std::string(15, 'k') + "\n"));
  EXPECT_NE(short_one.find("at least 16 characters"), std::string::npos) << short_one;
  EXPECT_NE(short_one.find(path_), std::string::npos) << "the message must name the file";
  // Whitespace does not count towards the length.
  EXPECT_NE(refusal(write("   " + std::string(15, 'k') + "   ")), "");
  EXPECT_NE(refusal(write("\n\n")), "");
}

TEST_F(TokenFileTest, SeparatorsAndQuotesAreRefused) {
  for (const char* bad : {"0123456789 abcdef", "0123456789;abcdef", "0123456789,abcdef",
                          "0123456789\"abcdef", "01234567\t89abcdef"}) {
    const std::string why = refusal(write(bad));
    EXPECT_NE(why.find("must not contain"), std::string::npos) << bad << ": " << why;
  }
}

TEST_F(TokenFileTest, AnUnreadableFileIsNamedAsSuch) {
  const std::string why = refusal(path_ + "-missing");
  EXPECT_NE(why.find("cannot be read"), std::string::npos) << why;
  EXPECT_NE(why.find(path_ + "-missing"), std::string::npos) << why;
}

TEST(AccessTokenCompareTest, EqualOnlyWhenEveryByteAndTheLengthAgree) {
  const std::string secret = "0123456789abcdef";
  EXPECT_TRUE(sameSecret(secret, "0123456789abcdef"));
  EXPECT_FALSE(sameSecret(secret, "X123456789abcdef"));  // first byte
  EXPECT_FALSE(sameSecret(secret, "01234567X9abcdef"));  // a middle byte
  EXPECT_FALSE(sameSecret(secret, "0123456789abcdeX"));  // last byte
  EXPECT_FALSE(sameSecret(secret, "0123456789abcde"));   // a prefix
  EXPECT_FALSE(sameSecret(secret, "0123456789abcdef0"));
  EXPECT_FALSE(sameSecret(secret, ""));
  EXPECT_FALSE(sameSecret("", secret));
  // A difference the zero padding of the shorter string would hide.
  EXPECT_FALSE(sameSecret("abc", std::string("abc\0", 4)));
  EXPECT_TRUE(sameSecret("", ""));
}

}  // namespace
}  // namespace arl
