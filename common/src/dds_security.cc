#include "haul/common/dds_security.h"

#include <fnmatch.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <algorithm>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

#include "haul/common/dds.h"

namespace haul::dds {
namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

void FreeCertStack(STACK_OF(X509) * s) { sk_X509_free(s); }
using CertStack = std::unique_ptr<STACK_OF(X509), Deleter<STACK_OF(X509), FreeCertStack>>;

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw DdsError("DDS Security: " + path + ": " + what);
}

// The reason of OpenSSL's last error, emptied from its queue.
std::string OpenSslReason() {
  std::string reason;
  for (unsigned long e = ERR_get_error(); e != 0; e = ERR_get_error()) {
    const char* r = ERR_reason_error_string(e);
    if (reason.empty() && r != nullptr) reason = r;
  }
  return reason.empty() ? "unknown OpenSSL error" : reason;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Fail(path,
         "cannot read this file (make the security folder with deploy/security/haul-security "
         "and install it; deploy/security/README.md)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Bio MemoryBio(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

std::string Text(const ASN1_TIME* t) {
  Bio out(BIO_new(BIO_s_mem()));
  ASN1_TIME_print(out.get(), t);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

std::string SubjectOf(const X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

Cert LoadCertificate(const std::string& path) {
  const std::string text = ReadFile(path);
  Bio bio = MemoryBio(text);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) Fail(path, "not a PEM X.509 certificate (" + OpenSslReason() + ")");
  return cert;
}

void CheckValidity(const std::string& path, const X509* cert, int64_t now_unix_s) {
  time_t now = static_cast<time_t>(now_unix_s);
  if (X509_cmp_time(X509_get0_notBefore(cert), &now) > 0) {
    Fail(path, "certificate not valid before " + Text(X509_get0_notBefore(cert)) +
                   " (is this host's clock right?)");
  }
  if (X509_cmp_time(X509_get0_notAfter(cert), &now) < 0) {
    Fail(path, "certificate expired on " + Text(X509_get0_notAfter(cert)) +
                   " (issue a new one: haul-security issue)");
  }
}

Store StoreOf(X509* ca, int64_t now_unix_s) {
  Store store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), static_cast<time_t>(now_unix_s));
  return store;
}

void CheckIssuedBy(const SecurityFiles& f, X509* cert, X509* identity_ca, int64_t now_unix_s) {
  Store store = StoreOf(identity_ca, now_unix_s);
  StoreCtx ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert, nullptr);
  if (X509_verify_cert(ctx.get()) != 1) {
    Fail(f.certificate, std::string("not a certificate of the identity CA ") + f.identity_ca +
                            ": " +
                            X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
  }
}

void CheckKey(const SecurityFiles& f, X509* cert) {
  const std::string text = ReadFile(f.private_key);
  Bio bio = MemoryBio(text);
  Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
  if (!key) {
    Fail(f.private_key, "not an unencrypted PEM private key (" + OpenSslReason() + ")");
  }
  if (X509_check_private_key(cert, key.get()) != 1) {
    ERR_clear_error();
    Fail(f.private_key, "not the private key of " + f.certificate);
  }
}

// The signed document's content, verified as signed by `ca` itself and by nothing else.
std::string VerifiedContent(const std::string& path, const std::string& ca_path, X509* ca,
                            int64_t now_unix_s) {
  const std::string text = ReadFile(path);
  Bio bio = MemoryBio(text);
  BIO* content = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &content));
  Bio content_owner(content);
  if (!p7) {
    Fail(path, "not an S/MIME signed document (" + OpenSslReason() +
                   "; sign it with haul-security, which runs openssl smime -sign -text)");
  }
  Store store = StoreOf(ca, now_unix_s);
  CertStack signers(sk_X509_new_null());
  sk_X509_push(signers.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), signers.get(), store.get(), content, out.get(),
                   PKCS7_TEXT | PKCS7_NOINTERN) != 1) {
    const unsigned long e = ERR_peek_error();
    std::string why = OpenSslReason();
    if (ERR_GET_REASON(e) == PKCS7_R_DIGEST_FAILURE) {
      why = "the document was changed after it was signed (" + why + ")";
    } else if (ERR_GET_REASON(e) == PKCS7_R_SIGNER_CERTIFICATE_NOT_FOUND) {
      why = "it was not signed by that CA (" + why + ")";
    }
    Fail(path, "signature does not verify against the permissions CA " + ca_path + ": " + why);
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(n));
}

// Attributes of an RFC 2253 name, trimmed and sorted, so that order and spacing do not matter.
std::vector<std::string> NameParts(const std::string& name) {
  std::vector<std::string> parts;
  std::stringstream in(name);
  for (std::string part; std::getline(in, part, ',');) {
    part.erase(0, part.find_first_not_of(" \t"));
    part.erase(part.find_last_not_of(" \t") + 1);
    const size_t eq = part.find('=');
    if (eq != std::string::npos) {
      std::string type = part.substr(0, eq), value = part.substr(eq + 1);
      type.erase(type.find_last_not_of(" \t") + 1);
      value.erase(0, value.find_first_not_of(" \t"));
      part = type + "=" + value;
    }
    parts.push_back(part);
  }
  std::sort(parts.begin(), parts.end());
  return parts;
}

std::vector<std::string> Matches(const std::string& text, const std::regex& re) {
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator();
       ++it) {
    out.push_back((*it)[1].str());
  }
  return out;
}

// The topic expressions of every <publish> (or <subscribe>) block of the first grant.
std::vector<std::string> Topics(const std::string& grant, const std::string& kind) {
  const std::regex block("<" + kind + ">([\\s\\S]*?)</" + kind + ">");
  const std::regex topic("<topic>\\s*([^<]*?)\\s*</topic>");
  std::vector<std::string> topics;
  for (const std::string& b : Matches(grant, block)) {
    for (const std::string& t : Matches(b, topic)) topics.push_back(t);
  }
  return topics;
}

// The domain ids of every <domains> block: <id>N</id> and <id_range><min>A</min><max>B</max>.
std::vector<DomainRange> Domains(const std::string& text) {
  std::vector<DomainRange> out;
  for (const std::string& block : Matches(text, std::regex("<domains>([\\s\\S]*?)</domains>"))) {
    for (const std::string& id : Matches(block, std::regex("<id>\\s*([0-9]+)\\s*</id>"))) {
      const uint32_t v = static_cast<uint32_t>(std::stoul(id));
      out.push_back({v, v});
    }
    const std::regex range("<id_range>\\s*<min>\\s*([0-9]+)\\s*</min>\\s*<max>\\s*([0-9]+)");
    for (auto it = std::sregex_iterator(block.begin(), block.end(), range);
         it != std::sregex_iterator(); ++it) {
      out.push_back({static_cast<uint32_t>(std::stoul((*it)[1].str())),
                     static_cast<uint32_t>(std::stoul((*it)[2].str()))});
    }
  }
  return out;
}

std::string DomainList(const std::vector<DomainRange>& domains) {
  std::string list;
  for (const DomainRange& d : domains) {
    list += (list.empty() ? "" : ", ") + std::to_string(d.min) +
            (d.max == d.min ? "" : ".." + std::to_string(d.max));
  }
  return list.empty() ? "none" : list;
}

Grant ParseGrant(const SecurityFiles& f, const std::string& document, X509* cert) {
  const std::vector<std::string> grants =
      Matches(document, std::regex("<grant\\b[^>]*>([\\s\\S]*?)</grant>"));
  if (grants.empty()) Fail(f.permissions, "no <grant> in the signed permissions document");
  Grant g;
  const std::vector<std::string> subject =
      Matches(grants[0], std::regex("<subject_name>\\s*([^<]*?)\\s*</subject_name>"));
  if (subject.empty()) Fail(f.permissions, "its grant has no <subject_name>");
  g.subject_name = subject[0];
  const std::string cert_subject = SubjectOf(cert);
  if (NameParts(g.subject_name) != NameParts(cert_subject)) {
    Fail(f.permissions, "grants subject '" + g.subject_name + "', but " + f.certificate + " is '" +
                            cert_subject + "' (permissions of another role?)");
  }
  g.publish = Topics(grants[0], "publish");
  g.subscribe = Topics(grants[0], "subscribe");
  g.domains = Domains(grants[0]);
  return g;
}

void CheckTwoCas(const SecurityFiles& f, X509* identity_ca, X509* permissions_ca) {
  if (X509_cmp(identity_ca, permissions_ca) == 0 ||
      EVP_PKEY_eq(X509_get0_pubkey(identity_ca), X509_get0_pubkey(permissions_ca)) == 1) {
    Fail(f.permissions_ca, "the same CA as " + f.identity_ca +
                               ": with one CA, Fast DDS 2.9.1 accepts permissions that any "
                               "participant signs for itself (CVE-2023-24010); use two CAs "
                               "(haul-security init makes them)");
  }
}

}  // namespace

std::string AgentRole(uint32_t robot_id) { return "agent-" + std::to_string(robot_id); }

SecurityFiles SecurityFilesFor(const std::string& dir, const std::string& role) {
  const std::string d = dir.empty() || dir.back() == '/' ? dir : dir + "/";
  return {d + "identity_ca.cert.pem", d + "permissions_ca.cert.pem", d + "governance.p7s",
          d + role + "/cert.pem",     d + role + "/key.pem",         d + role + "/permissions.p7s"};
}

std::vector<std::string> SharedSecurityFiles(const std::string& dir) {
  const SecurityFiles f = SecurityFilesFor(dir, "");
  return {f.identity_ca, f.permissions_ca, f.governance};
}

Grant CheckSecurityFiles(const SecurityFiles& f, int64_t now_unix_s) {
  ERR_clear_error();
  Cert identity_ca = LoadCertificate(f.identity_ca);
  CheckValidity(f.identity_ca, identity_ca.get(), now_unix_s);
  Cert permissions_ca = LoadCertificate(f.permissions_ca);
  CheckValidity(f.permissions_ca, permissions_ca.get(), now_unix_s);
  CheckTwoCas(f, identity_ca.get(), permissions_ca.get());
  Cert cert = LoadCertificate(f.certificate);
  CheckValidity(f.certificate, cert.get(), now_unix_s);
  CheckIssuedBy(f, cert.get(), identity_ca.get(), now_unix_s);
  CheckKey(f, cert.get());
  const std::string governance =
      VerifiedContent(f.governance, f.permissions_ca, permissions_ca.get(), now_unix_s);
  const std::string permissions =
      VerifiedContent(f.permissions, f.permissions_ca, permissions_ca.get(), now_unix_s);
  Grant g = ParseGrant(f, permissions, cert.get());
  g.governance_domains = Domains(governance);
  return g;
}

bool DomainsCover(const std::vector<DomainRange>& domains, uint32_t domain_id) {
  return std::any_of(domains.begin(), domains.end(), [&](const DomainRange& d) {
    return d.min <= domain_id && domain_id <= d.max;
  });
}

void CheckDomain(const SecurityFiles& f, const Grant& g, uint32_t domain_id) {
  const std::string fix =
      " (make it for this domain: haul-security ... --domain " + std::to_string(domain_id) + ")";
  if (!DomainsCover(g.governance_domains, domain_id)) {
    Fail(f.governance, "has rules for domain " + DomainList(g.governance_domains) + ", not " +
                           std::to_string(domain_id) + fix);
  }
  if (!DomainsCover(g.domains, domain_id)) {
    Fail(f.permissions,
         "grants domain " + DomainList(g.domains) + ", not " + std::to_string(domain_id) + fix);
  }
}

bool GrantCovers(const std::vector<std::string>& expressions, const std::string& topic) {
  return std::any_of(expressions.begin(), expressions.end(), [&](const std::string& e) {
    return fnmatch(e.c_str(), topic.c_str(), FNM_NOESCAPE) == 0;
  });
}

}  // namespace haul::dds
