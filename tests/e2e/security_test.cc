// TLS, bearer tokens and roles against a real server (docs/security.md). The tests make a
// throw-away CA and server certificate with the openssl command.

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include <google/protobuf/descriptor.h>
#include <grpcpp/generic/generic_stub.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "client/objects_client.h"
#include "tests/e2e/e2e_support.h"
#include "tests/support/certificates.h"
#include "tests/support/server_process.h"
#include "tests/support/temp_dir.h"

namespace semap::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kAgentToken[] = "agent-0123456789abcdef";
constexpr char kPlannerToken[] = "planner-0123456789abcdef";
constexpr char kUserToken[] = "user-0123456789abcdef";
constexpr char kAdminToken[] = "admin-0123456789abcdef";

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    MakeCertificates(*dir_);
    std::ofstream(dir_->File("tokens")) << "# role token\nagent " << kAgentToken << "\nplanner " << kPlannerToken
                                        << "\nuser " << kUserToken << "\nadmin " << kAdminToken << "\n";
    auto started = ServerProcess::Start(dir_->File("data"),
                                        {"--tls-cert", dir_->File("server.pem"), "--tls-key", dir_->File("server.key"),
                                         "--tokens", dir_->File("tokens")});
    ASSERT_TRUE(started.ok()) << started.status();
    server_ = started->release();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  static client::SemapClient As(const std::string& token) {
    return client::SemapClient(server_->address(), {ReadText(dir_->File("ca.pem")), token});
  }
  static TempDir* dir_;
  static ServerProcess* server_;
};

TempDir* SecurityTest::dir_ = nullptr;
ServerProcess* SecurityTest::server_ = nullptr;

TEST_F(SecurityTest, HealthIsOpenAndEveryOtherCallNeedsAKnownToken) {
  EXPECT_EQ(*As("").Health(), "SERVING");
  const absl::Status none = As("").ListMaps().status();
  EXPECT_EQ(none.code(), absl::StatusCode::kUnauthenticated) << none;
  EXPECT_THAT(std::string(none.message()), HasSubstr("authorization: Bearer"));
  EXPECT_EQ(As("guessed-0123456789abcdef").ListMaps().status().code(), absl::StatusCode::kUnauthenticated);
  EXPECT_EQ(As("").GetMap("any").status().code(), absl::StatusCode::kUnauthenticated);
  client::SemapClient anonymous = As("");
  const Exchange stream = StreamAll(anonymous, RoomWireFrames(1, "any"));
  EXPECT_EQ(stream.summary.status.code(), absl::StatusCode::kUnauthenticated);
}

TEST_F(SecurityTest, EachRoleMakesItsCallsAndIsDeniedTheOthers) {
  EXPECT_EQ(As(kUserToken).CreateMap("lab", "", 0.0).status().code(), absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(As(kAgentToken).CreateMap("lab", "", 0.0).status().code(), absl::StatusCode::kPermissionDenied);
  ASSERT_TRUE(As(kAdminToken).CreateMap("lab", "", 0.0).ok());
  // The agent streams and reads its session back; the planner may only read.
  client::SemapClient agent = As(kAgentToken), planner = As(kPlannerToken);
  EXPECT_EQ(StreamAll(agent, RoomWireFrames(3, "lab")).summary.frames_accepted, 3u);
  EXPECT_EQ(agent.GetMap("lab")->sessions(0).durable_sequence(), 3u);
  EXPECT_EQ(StreamAll(planner, RoomWireFrames(4, "lab")).summary.status.code(), absl::StatusCode::kPermissionDenied);
  EXPECT_TRUE(As(kPlannerToken).GetStaticMap("lab", v1::MAP_FORMAT_PNG).ok());
  // Naming: the user is let through (to an unknown object), the planner and agent are not.
  auto label = [&](const std::string& token) {
    client::SemapClient c = As(token);
    return client::ObjectsClient(c.channel(), c.address()).LabelObject("lab", 999, "chair").status().code();
  };
  EXPECT_EQ(label(kUserToken), absl::StatusCode::kNotFound);
  EXPECT_EQ(label(kPlannerToken), absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(label(kAgentToken), absl::StatusCode::kPermissionDenied);
  // Refining changes objects as naming does.
  auto refine = [&](const std::string& token) {
    client::SemapClient c = As(token);
    return client::ObjectsClient(c.channel(), c.address()).Refine("lab").status().code();
  };
  EXPECT_EQ(refine(kUserToken), absl::StatusCode::kOk);
  EXPECT_EQ(refine(kPlannerToken), absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(refine(kAgentToken), absl::StatusCode::kPermissionDenied);
  // Only a person may answer; a planner may read the questions.
  auto answer = [&](const std::string& token) {
    client::SemapClient c = As(token);
    return client::ObjectsClient(c.channel(), c.address()).AnswerQuestion("lab", "name:999", "chair").status().code();
  };
  EXPECT_EQ(answer(kUserToken), absl::StatusCode::kNotFound);
  EXPECT_EQ(answer(kPlannerToken), absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(answer(kAgentToken), absl::StatusCode::kPermissionDenied);
  {
    client::SemapClient c = As(kPlannerToken);
    v1::ListQuestionsRequest list;
    list.set_site_id("lab");
    EXPECT_TRUE(client::ObjectsClient(c.channel(), c.address()).ListQuestions(list).ok());
    v1::PeopleSeenRequest people;  // how many people were seen where is read too
    people.set_site_id("lab");
    EXPECT_TRUE(client::ObjectsClient(c.channel(), c.address()).PeopleSeen(people).ok());
  }

  EXPECT_EQ(As(kUserToken).DeleteMap("lab").code(), absl::StatusCode::kPermissionDenied);
  EXPECT_TRUE(As(kAdminToken).DeleteMap("lab").ok());
}

// Every RPC of every service in proto/semap/v1, read from the protos' own descriptors: a
// new RPC appears here by itself, and fails the test until the table below gives it its
// rule (and its handler authorises the call).
std::vector<std::string> EveryMethod() {
  std::vector<std::string> methods;
  for (const auto& entry : std::filesystem::directory_iterator(SEMAP_PROTO_DIR "/semap/v1")) {
    if (entry.path().extension() != ".proto") continue;
    const google::protobuf::FileDescriptor* file = google::protobuf::DescriptorPool::generated_pool()->FindFileByName(
        "semap/v1/" + entry.path().filename().string());
    if (file == nullptr) {
      ADD_FAILURE() << entry.path() << " is not compiled into the tests";
      continue;
    }
    for (int s = 0; s < file->service_count(); ++s) {
      const google::protobuf::ServiceDescriptor* service = file->service(s);
      for (int m = 0; m < service->method_count(); ++m) {
        methods.push_back("/" + service->full_name() + "/" + service->method(m)->name());
      }
    }
  }
  return methods;
}

// The roles each RPC admits (docs/security.md).
const std::map<std::string, std::vector<const char*>>& RolesAdmitted() {
  static const auto* const kTable = [] {
    const std::vector<const char*> read = {kAgentToken, kPlannerToken, kUserToken, kAdminToken};
    const std::vector<const char*> name = {kUserToken, kAdminToken};
    const std::vector<const char*> ingest = {kAgentToken, kAdminToken};
    const std::vector<const char*> admin = {kAdminToken};
    return new std::map<std::string, std::vector<const char*>>{
        {"/semap.v1.Ingest/StreamFrames", ingest},   {"/semap.v1.Maps/CreateMap", admin},
        {"/semap.v1.Maps/ListMaps", read},           {"/semap.v1.Maps/GetMap", read},
        {"/semap.v1.Maps/GetStaticMap", read},       {"/semap.v1.Maps/DeleteMap", admin},
        {"/semap.v1.Objects/ListObjects", read},     {"/semap.v1.Objects/GetObject", read},
        {"/semap.v1.Objects/WhereIs", read},         {"/semap.v1.Objects/ObjectsNear", read},
        {"/semap.v1.Objects/LabelObject", name},     {"/semap.v1.Objects/SuggestLooks", read},
        {"/semap.v1.Objects/Refine", name},          {"/semap.v1.Objects/ListQuestions", read},
        {"/semap.v1.Objects/AnswerQuestion", name},  {"/semap.v1.Objects/PeopleSeen", read},
        {"/semap.v1.Objects/WatchEvents", read},
    };
  }();
  return *kTable;
}

// Calls `method` with one empty request as a stream (which serves every kind of RPC) and
// returns how it ended; a call left open (a watch) ends at its deadline.
grpc::Status CallWithEmptyRequest(const std::shared_ptr<grpc::Channel>& channel, const std::string& method) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
  grpc::CompletionQueue queue;
  std::unique_ptr<grpc::GenericClientAsyncReaderWriter> call = stub.PrepareCall(&context, method, &queue);
  void* tag = nullptr;
  bool ok = false;
  call->StartCall(reinterpret_cast<void*>(1));
  queue.Next(&tag, &ok);
  grpc::Slice nothing("");
  const grpc::ByteBuffer empty(&nothing, 1);
  call->Write(empty, reinterpret_cast<void*>(2));
  queue.Next(&tag, &ok);
  call->WritesDone(reinterpret_cast<void*>(3));
  queue.Next(&tag, &ok);
  // The answers are read (and dropped): the status comes after them.
  grpc::ByteBuffer answer;
  do {
    call->Read(&answer, reinterpret_cast<void*>(5));
    queue.Next(&tag, &ok);
  } while (ok);
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(4));
  queue.Next(&tag, &ok);
  queue.Shutdown();
  while (queue.Next(&tag, &ok)) {
  }
  return status;
}

TEST_F(SecurityTest, EveryRpcOfEveryServiceNeedsATokenAndAdmitsOnlyItsRoles) {
  const std::vector<std::string> methods = EveryMethod();
  ASSERT_GE(methods.size(), RolesAdmitted().size());
  for (const std::string& method : methods) {
    auto rule = RolesAdmitted().find(method);
    if (rule == RolesAdmitted().end()) {
      ADD_FAILURE() << method << " has no role rule in this test (nor, perhaps, in its handler)";
      continue;
    }
    EXPECT_EQ(CallWithEmptyRequest(As("").channel(), method).error_code(), grpc::StatusCode::UNAUTHENTICATED) << method;
    for (const char* token : {kAgentToken, kPlannerToken, kUserToken, kAdminToken}) {
      const bool admitted = std::find(rule->second.begin(), rule->second.end(), token) != rule->second.end();
      const grpc::Status status = CallWithEmptyRequest(As(token).channel(), method);
      if (admitted) {
        EXPECT_NE(status.error_code(), grpc::StatusCode::PERMISSION_DENIED) << method << " " << token;
        EXPECT_NE(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << method << " " << token;
      } else {
        EXPECT_EQ(status.error_code(), grpc::StatusCode::PERMISSION_DENIED) << method << " " << token;
      }
    }
  }
}

TEST_F(SecurityTest, PlainTcpIsRefusedAndNoTokenIsEverLogged) {
  client::SemapClient plain(server_->address(), {"", kAdminToken});
  EXPECT_EQ(plain.Health().status().code(), absl::StatusCode::kUnavailable);
  const std::string log = server_->Output();
  EXPECT_THAT(log, HasSubstr("(TLS), tokens required"));
  for (const char* token : {kAgentToken, kPlannerToken, kUserToken, kAdminToken}) {
    EXPECT_THAT(log, Not(HasSubstr(token)));
  }
}

TEST_F(SecurityTest, TheAgentBinaryStreamsWithItsTokenFromTheEnvironmentButCannotCreateSites) {
  setenv("SEMAP_TLS_CA", dir_->File("ca.pem").c_str(), 1);
  setenv("SEMAP_TOKEN", kAgentToken, 1);
  const auto [refused, why] =
      RunProgram(SEMAP_AGENT_BINARY, {"room", "--server", server_->address(), "--site", "unmade", "--rate", "max"});
  EXPECT_EQ(refused, 1);
  EXPECT_THAT(why, HasSubstr("an admin creates it (semap map create unmade)"));
  ASSERT_TRUE(As(kAdminToken).CreateMap("made", "", 0.0).ok());
  const auto [code, output] = RunProgram(SEMAP_AGENT_BINARY, {"room", "--server", server_->address(), "--site", "made",
                                                              "--rate", "max", "--frames", "20"});
  EXPECT_EQ(code, 0) << output;
  EXPECT_EQ(As(kPlannerToken).GetMap("made")->sessions(0).frames_accepted(), 20u);
  unsetenv("SEMAP_TLS_CA");
  unsetenv("SEMAP_TOKEN");
}

TEST(Exposure, BeyondLoopbackWithoutTlsAndTokensTheServerRefusesUnlessToldAndThenWarns) {
  TempDir dir;
  const auto [code, output] = RunServerToExit({"--data-dir", dir.File("a"), "--listen", "0.0.0.0:0"});
  EXPECT_EQ(code, 2);
  EXPECT_THAT(output, HasSubstr("beyond loopback) needs --tls-cert, --tls-key and --tokens"));
  auto server = ServerProcess::Start(dir.File("b"), {"--listen", "0.0.0.0:0", "--allow-insecure-remote", "on"});
  ASSERT_TRUE(server.ok()) << server.status();
  EXPECT_THAT((*server)->Output(), HasSubstr("WARNING: serving 0.0.0.0:0 beyond loopback without TLS"));
}

TEST(Exposure, ReflectionDescribesTheApiUnlessTurnedOff) {
  TempDir dir;
  const std::string method = "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo";
  auto on = ServerProcess::Start(dir.File("a"));
  ASSERT_TRUE(on.ok()) << on.status();
  EXPECT_EQ(CallWithEmptyRequest(client::SemapClient((*on)->address()).channel(), method).error_code(),
            grpc::StatusCode::OK);
  auto off = ServerProcess::Start(dir.File("b"), {"--reflection", "off"});
  ASSERT_TRUE(off.ok()) << off.status();
  EXPECT_EQ(CallWithEmptyRequest(client::SemapClient((*off)->address()).channel(), method).error_code(),
            grpc::StatusCode::UNIMPLEMENTED);
}

TEST(Exposure, ABadTokensFileNamesTheLineButNeverTheToken) {
  TempDir dir;
  std::ofstream(dir.File("tokens")) << "agent short-secret\n";
  const auto [code, output] = RunServerToExit({"--data-dir", dir.File("a"), "--tokens", dir.File("tokens")});
  EXPECT_EQ(code, 2);
  EXPECT_THAT(output, HasSubstr("tokens:1: a token has 12 characters; it needs 16 to 256"));
  EXPECT_THAT(output, Not(HasSubstr("short-secret")));
  std::ofstream(dir.File("tokens")) << "root 0123456789abcdef0123\n";
  EXPECT_THAT(RunServerToExit({"--data-dir", dir.File("a"), "--tokens", dir.File("tokens")}).second,
              HasSubstr("expected 'ROLE TOKEN' with ROLE agent, planner, user or admin"));
  const auto [half, why] = RunServerToExit({"--data-dir", dir.File("a"), "--tls-cert", dir.File("x.pem")});
  EXPECT_EQ(half, 2);
  EXPECT_THAT(why, HasSubstr("--tls-cert and --tls-key go together"));
}

}  // namespace
}  // namespace semap::testing
