#include "tests/support/certificates.h"

#include <fstream>

#include <gtest/gtest.h>

#include "tests/support/server_process.h"

namespace semap::testing {
namespace {

void Openssl(const std::vector<std::string>& args) {
  const auto [code, output] = RunProgram("/usr/bin/openssl", args);
  ASSERT_EQ(code, 0) << output;
}

}  // namespace

void MakeCertificates(const TempDir& dir) {
  const std::vector<std::string> ec = {"-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"};
  std::vector<std::string> ca = {"req", "-x509", "-days", "1", "-subj", "/CN=semap test CA",
                                 "-keyout", dir.File("ca.key"), "-out", dir.File("ca.pem")};
  ca.insert(ca.begin() + 2, ec.begin(), ec.end());
  Openssl(ca);
  std::vector<std::string> request = {"req", "-subj", "/CN=localhost", "-keyout", dir.File("server.key"),
                                      "-out", dir.File("server.csr")};
  request.insert(request.begin() + 1, ec.begin(), ec.end());
  Openssl(request);
  std::ofstream(dir.File("san.cnf")) << "subjectAltName=DNS:localhost,IP:127.0.0.1\n";
  Openssl({"x509", "-req", "-days", "1", "-in", dir.File("server.csr"), "-CA", dir.File("ca.pem"), "-CAkey",
           dir.File("ca.key"), "-CAcreateserial", "-extfile", dir.File("san.cnf"), "-out", dir.File("server.pem")});
}

}  // namespace semap::testing
