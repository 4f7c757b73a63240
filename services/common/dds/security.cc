// Checks of a --security directory with OpenSSL's libcrypto, and the Fast DDS properties that
// turn the builtin security plugins on.
#include "services/common/dds/security.h"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace arl::dds {
namespace {

template <class T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void fail(const std::string& dir, const std::string& what) {
  throw std::runtime_error("DDS Security (--security " + dir + "): " + what);
}

std::string opensslError() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  if (e == 0) return "no detail from OpenSSL";
  char buf[256];
  ERR_error_string_n(e, buf, sizeof(buf));
  return buf;
}

// The whole file, or a failure naming it: missing and unreadable are told apart.
std::string readFile(const std::string& dir, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    fail(dir, "missing " + path +
                  " (DIR must hold ca.pem, governance.smime, cert.pem, key.pem and "
                  "permissions.smime; deploy/security/make-pki.sh OUT ROLE makes OUT/ROLE)");
  }
  if (!std::filesystem::is_regular_file(path, ec))
    fail(dir, "cannot read " + path + ": not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(dir, "cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) fail(dir, "cannot read " + path + ": " + std::strerror(errno));
  return s.str();
}

Bio memory(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

Cert loadCertificate(const std::string& dir, const std::string& path) {
  const std::string text = readFile(dir, path);
  Cert c(PEM_read_bio_X509(memory(text).get(), nullptr, nullptr, nullptr));
  if (!c) fail(dir, path + " is not a PEM certificate (" + opensslError() + ")");
  return c;
}

std::string timeText(const ASN1_TIME* t) {
  Bio b(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(b.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

std::string subjectOf(const X509* c) {
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(c), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

void checkDates(const std::string& dir, const std::string& path, const X509* c) {
  const ASN1_TIME* from = X509_get0_notBefore(c);
  const ASN1_TIME* until = X509_get0_notAfter(c);
  if (X509_cmp_current_time(from) > 0) {
    fail(dir, path + " is not valid yet: valid from " + timeText(from) + " until " +
                  timeText(until) + " (check this machine's clock, or issue a new one)");
  }
  if (X509_cmp_current_time(until) < 0) {
    fail(dir, path + " expired on " + timeText(until) + " (valid from " + timeText(from) +
                  "): issue a new one with deploy/security/make-pki.sh");
  }
}

// Verifies the S/MIME document `text` against `ca` with PKCS7 `flags`; the content, or nullopt.
std::optional<std::string> verified(const std::string& text, X509* ca, int flags) {
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(memory(text).get(), &content_raw));
  Bio content(content_raw);
  if (!p7) return std::nullopt;
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  // The CA itself signs the documents (DDS Security's permissions CA): any purpose.
  X509_STORE_set_purpose(store.get(), X509_PURPOSE_ANY);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), flags) != 1) {
    return std::nullopt;
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

// The signed document's content, verified against the CA; a failure names the file.
std::string verifySigned(const std::string& dir, const std::string& path, X509* ca) {
  const std::string text = readFile(dir, path);
  {
    BIO* content_raw = nullptr;
    Pkcs7 p7(SMIME_read_PKCS7(memory(text).get(), &content_raw));
    Bio content(content_raw);
    if (!p7) fail(dir, path + " is not an S/MIME signed document (" + opensslError() + ")");
  }
  // Fast DDS verifies as text/plain (PKCS7_TEXT): a document signed without `-text` is refused.
  if (std::optional<std::string> content = verified(text, ca, PKCS7_TEXT)) return *content;
  const std::string why = opensslError();
  if (verified(text, ca, 0)) {
    ERR_clear_error();
    fail(dir, path + " is signed by the CA but not as text/plain, which Fast DDS requires: sign " +
                  "it with `openssl smime -sign -text` (make-pki.sh does)");
  }
  ERR_clear_error();
  fail(dir, path + " is not signed by the CA in " + dir + "/ca.pem (" + why +
                "): sign it with that CA (make-pki.sh does)");
}

std::string between(const std::string& s, const std::string& open, const std::string& close) {
  const size_t a = s.find(open);
  if (a == std::string::npos) return {};
  const size_t b = s.find(close, a + open.size());
  if (b == std::string::npos) return {};
  return s.substr(a + open.size(), b - a - open.size());
}

// "CN=a, O=b" and "CN=a,O=b" are the same name; the order of the parts is not ignored (Fast
// DDS compares in order too).
std::string normalised(const std::string& name) {
  std::string out;
  bool after_separator = true;
  for (char c : name) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      if (after_separator) continue;
    }
    after_separator = c == ',' || c == '=';
    if (after_separator) {
      while (!out.empty() && out.back() == ' ') out.pop_back();
    }
    out += c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// "2026-12-16T18:02:54" (xs:dateTime, UTC); -1 when unreadable.
std::time_t xmlTime(const std::string& s) {
  std::tm tm{};
  std::istringstream in(s);
  in >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (in.fail()) return -1;
  return timegm(&tm);
}

}  // namespace

SecurityIdentity checkSecurityFiles(const std::string& dir) {
  const SecurityFiles f{dir};
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    fail(dir,
         "no such directory (make one with deploy/security/make-pki.sh OUT ROLE and pass "
         "OUT/ROLE)");
  }
  Cert ca = loadCertificate(dir, f.ca());
  if (X509_check_ca(ca.get()) < 1) {
    fail(dir, f.ca() + " is not a CA certificate (it needs basicConstraints=critical,CA:true)");
  }
  checkDates(dir, f.ca(), ca.get());
  Cert cert = loadCertificate(dir, f.certificate());
  checkDates(dir, f.certificate(), cert.get());
  {
    Store store(X509_STORE_new());
    X509_STORE_add_cert(store.get(), ca.get());
    StoreCtx ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1) {
      const int e = X509_STORE_CTX_get_error(ctx.get());
      fail(dir, f.certificate() + " (" + subjectOf(cert.get()) + ") is not signed by the CA in " +
                    f.ca() + " (" + subjectOf(ca.get()) + "): " + X509_verify_cert_error_string(e));
    }
  }
  {
    const std::string text = readFile(dir, f.key());
    Key key(PEM_read_bio_PrivateKey(memory(text).get(), nullptr, nullptr, nullptr));
    if (!key) fail(dir, f.key() + " is not a PEM private key (" + opensslError() + ")");
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      fail(dir, f.key() + " is not the private key of " + f.certificate() +
                    ": they come from different identities");
    }
  }
  verifySigned(dir, f.governance(), ca.get());
  const std::string permissions = verifySigned(dir, f.permissions(), ca.get());
  const std::string subject = subjectOf(cert.get());
  const std::string granted = between(permissions, "<subject_name>", "</subject_name>");
  if (granted.empty()) fail(dir, f.permissions() + " has no <subject_name>");
  if (normalised(granted) != normalised(subject)) {
    fail(dir, f.permissions() + " grants subject '" + granted + "' but " + f.certificate() +
                  " is '" + subject + "': the permissions are for another identity");
  }
  const std::string not_before = between(permissions, "<not_before>", "</not_before>");
  const std::string not_after = between(permissions, "<not_after>", "</not_after>");
  const std::time_t now = std::time(nullptr);
  const std::time_t from = xmlTime(not_before), until = xmlTime(not_after);
  if (from < 0 || until < 0) {
    fail(dir,
         f.permissions() + ": unreadable <validity> ('" + not_before + "', '" + not_after + "')");
  }
  if (now < from) fail(dir, f.permissions() + " grant is not valid yet: from " + not_before);
  if (now > until) fail(dir, f.permissions() + " grant expired on " + not_after);
  return {subject, timeText(X509_get0_notAfter(cert.get()))};
}

void addSecurityProperties(eprosima::fastdds::dds::DomainParticipantQos& qos,
                           const std::string& dir) {
  const SecurityFiles f{std::filesystem::absolute(dir).lexically_normal().string()};
  auto& p = qos.properties().properties();
  auto set = [&](const std::string& name, const std::string& value) {
    p.emplace_back(name, value);
  };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.ca());
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate());
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.key());
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.ca());
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance());
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions());
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace arl::dds
