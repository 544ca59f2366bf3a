#ifndef SEMAP_TESTS_SUPPORT_CERTIFICATES_H_
#define SEMAP_TESTS_SUPPORT_CERTIFICATES_H_

#include "tests/support/temp_dir.h"

namespace semap::testing {

// A throw-away CA (ca.pem, ca.key) and a certificate for localhost and 127.0.0.1 that it
// signed (server.pem, server.key), made with the openssl command in `dir`. Fails the
// calling test if openssl does.
void MakeCertificates(const TempDir& dir);

}  // namespace semap::testing

#endif  // SEMAP_TESTS_SUPPORT_CERTIFICATES_H_
