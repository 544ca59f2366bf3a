#ifndef SEMAP_CLIENT_OBJECT_COMMANDS_H_
#define SEMAP_CLIENT_OBJECT_COMMANDS_H_

#include <optional>
#include <string>
#include <vector>

#include "client/objects_client.h"

namespace semap::client {

// The object commands of the `semap` CLI and their options.
struct ObjectCommand {
  std::vector<std::string> words;  // e.g. {"objects", "house"}
  bool json = false;
  bool labelled = false, unlabelled = false, remove = false;
  bool moving = false;  // objects: things that move on their own too
  std::optional<std::vector<double>> near;  // x, y, radius
  double since = 0.0;                       // objects, people: seen since then (Unix seconds)
  std::optional<std::vector<double>> from;  // looks: x, y
  uint32_t max_results = 0;                 // looks, questions: 0 = the server's default
  std::string pictures;                     // questions: a directory to write each picture to
};

// Prints the server's refusal ("semap: NOT_FOUND: ...") and returns exit status 1.
int Fail(const absl::Status& status);
// Prints a response as JSON with the proto's field names.
void PrintJson(const google::protobuf::Message& message);

// Whether `verb` is one of them: objects, object, label, where-is, watch,
// looks, refine, questions, answer, people.
bool IsObjectCommand(const std::string& verb);

// Runs one; returns the exit status (0 ok, 1 the server said no, 2 bad usage), printing
// a readable table or, with json, the responses as JSON.
int RunObjectCommand(ObjectsClient& objects, const ObjectCommand& command);

}  // namespace semap::client

#endif  // SEMAP_CLIENT_OBJECT_COMMANDS_H_
