// Fuzzes PUT /v1/maps/{id} end to end: a real fa-server Service (the server library, in this process) on a
// loopback port with a private map folder, driven over real HTTP. The OccupancyGrid JSON decoding lives in
// the route handler, so this reaches it without duplicating it. The first input byte picks the body's kind:
// 0 OccupancyGrid JSON, 1 PNG, 2 PGM, 3 OctoMap .bt; the rest is the body.
// Properties: never a 5xx; every answer is JSON (a listing) or problem+json; a refused upload leaves the
// map that was there before intact (same version, still loadable).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

// The project's headers (Eigen) before httplib.h: in the other order clang 14 rejects Eigen's product
// kernels.
#include "followahead/io/weights_io.hpp"
#include "followahead/server/service.hpp"
#include "fuzz_common.hpp"

#include <httplib.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

using namespace followahead;
namespace fs = std::filesystem;

namespace {
struct Fixture {
  fs::path dir;
  std::unique_ptr<server::Service> service;
  std::thread runner;
  std::unique_ptr<httplib::Client> client;
  std::uint64_t version = 0;  // of the map "base", uploaded once at start
};
Fixture* g = nullptr;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_map_upload: %s\n", what.c_str());
  std::abort();
}

std::uint64_t versionOf(const std::string& id) {
  auto res = g->client->Get(("/v1/maps/" + id).c_str());
  if (!res || res->status != 200) fail("GET /v1/maps/" + id + " failed");
  return nlohmann::json::parse(res->body).at("version").get<std::uint64_t>();
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  g = new Fixture;
  std::string tmpl = (fs::temp_directory_path() / "fa_fuzz_upload_XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) fail("mkdtemp");
  g->dir = tmpl;
  fs::create_directories(g->dir / "maps");
  io::writeWeightsFile(fuzz::smallWeights(), g->dir / "weights.json");
  server::ServerConfig config;
  config.port = 0;
  config.weights = g->dir / "weights.json";
  config.maps = g->dir / "maps";
  config.threads = 1;
  config.http_threads = 4;
  config.max_body_kb = 1024;
  config.access_log = false;
  config.map_cache_mb = 16;
  config.allow_anonymous_writes = true;  // in-process and private: the uploads are what is fuzzed
  g->service = std::make_unique<server::Service>(config);
  const int port = g->service->bind();
  g->runner = std::thread([] { g->service->run(); });
  g->client = std::make_unique<httplib::Client>("127.0.0.1", port);
  g->client->set_tcp_nodelay(true);
  g->client->set_read_timeout(30, 0);
  for (int i = 0; i < 500 && !g->service->ready(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const std::string base = R"({"resolution":0.1,"width":3,"height":2,"origin":{"x":0,"y":0,"theta":0},)"
                           R"("data":[0,0,100,0,-1,0]})";
  auto res = g->client->Put("/v1/maps/base", base, "application/json");
  if (!res || (res->status != 201 && res->status != 200)) fail("cannot upload the base map");
  g->version = versionOf("base");
  std::atexit([] {
    g->service->stop();
    g->runner.join();
    std::error_code ec;
    fs::remove_all(g->dir, ec);
  });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* kTypes[] = {"application/json", "image/png", "image/x-portable-graymap",
                                 "application/octet-stream"};
  static const char* kQueries[] = {"", "?resolution=0.05&origin_x=-1&origin_y=2", "?resolution=0.1",
                                   "?format=bt"};
  const int kind = data[0] % 4;
  const std::string body = fuzz::bytes(data + 1, size - 1);
  // Odd first bytes replace the base map (so a refusal must leave it intact); even ones write a scratch id.
  const bool onto_base = (data[0] / 4) % 2 == 1;
  const std::string id = onto_base ? "base" : "scratch";
  auto res = g->client->Put(("/v1/maps/" + id + kQueries[kind]).c_str(), body, kTypes[kind]);
  if (!res) fail("no answer: " + httplib::to_string(res.error()));
  if (res->status >= 500) fail("status " + std::to_string(res->status) + ": " + res->body);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(res->body);
  } catch (const std::exception& e) {
    fail("the answer is not JSON: " + res->body);
  }
  const std::string type = res->get_header_value("Content-Type");
  if (res->status == 200 || res->status == 201) {
    if (type.rfind("application/json", 0) != 0) fail("a 2xx that is not application/json: " + type);
    if (onto_base) g->version = versionOf("base");
  } else {
    if (type.rfind("application/problem+json", 0) != 0) fail("an error that is not problem+json: " + type);
    if (!doc.contains("status") || doc["status"] != res->status)
      fail("problem status mismatch: " + res->body);
    if (onto_base && versionOf("base") != g->version) fail("a refused upload changed the base map");
  }
  return 0;
}
