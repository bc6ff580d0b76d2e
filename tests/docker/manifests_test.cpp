// The container files checked against each other and against the real fa-server binary: Dockerfile,
// compose.yaml and the Kubernetes manifests must name ports, paths and FA_* variables that the server really
// has.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <httplib.h>
#include <yaml-cpp/yaml.h>

#include "../common/fa_server.hpp"
#include "../common/free_port.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace {

const fs::path kSource = FA_SOURCE_DIR;
const fs::path kDocker = kSource / "docker";

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<YAML::Node> k8sDocuments() {
  std::vector<YAML::Node> docs;
  for (const auto& entry : fs::directory_iterator(kDocker / "k8s")) {
    if (entry.path().extension() != ".yaml" || entry.path().filename() == "kustomization.yaml") continue;
    for (const YAML::Node& doc : YAML::LoadAllFromFile(entry.path().string())) docs.push_back(doc);
  }
  return docs;
}

YAML::Node ofKind(const std::string& kind) {
  YAML::Node found;
  int count = 0;
  for (const YAML::Node& doc : k8sDocuments()) {
    if (doc["kind"].as<std::string>("") == kind) {
      found = doc;
      ++count;
    }
  }
  if (count != 1)
    throw std::runtime_error("expected one " + kind + " in docker/k8s, found " + std::to_string(count));
  return found;
}

YAML::Node serverContainer(const YAML::Node& deployment) {
  for (const YAML::Node& c : deployment["spec"]["template"]["spec"]["containers"]) {
    if (c["name"].as<std::string>() == "fa-server") return c;
  }
  throw std::runtime_error("no container fa-server in the Deployment");
}

std::map<std::string, std::string> containerEnv(const YAML::Node& container) {
  std::map<std::string, std::string> env;
  for (const YAML::Node& e : container["env"])
    env[e["name"].as<std::string>()] = e["value"].as<std::string>();
  return env;
}

int namedPort(const YAML::Node& container, const YAML::Node& port) {
  if (port.IsScalar() && std::regex_match(port.as<std::string>(), std::regex("[0-9]+")))
    return port.as<int>();
  for (const YAML::Node& p : container["ports"]) {
    if (p["name"].as<std::string>("") == port.as<std::string>()) return p["containerPort"].as<int>();
  }
  throw std::runtime_error("no container port named " + port.as<std::string>());
}

// Kubernetes quantities: "500m" / "2" CPUs, "256Mi" / "1Gi" / bytes.
double cpuOf(const std::string& q) {
  return q.back() == 'm' ? std::stod(q.substr(0, q.size() - 1)) / 1000.0 : std::stod(q);
}
double mebibytesOf(const std::string& q) {
  if (q.ends_with("Mi")) return std::stod(q.substr(0, q.size() - 2));
  if (q.ends_with("Gi")) return std::stod(q.substr(0, q.size() - 2)) * 1024.0;
  return std::stod(q) / (1024.0 * 1024.0);
}

struct Instruction {
  std::string keyword;  // upper case
  std::string args;
};

// Dockerfile instructions with continuation lines joined and comments dropped.
std::vector<Instruction> dockerfile() {
  std::istringstream in(readFile(kDocker / "Dockerfile"));
  std::vector<Instruction> out;
  std::string line, joined;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    if (!line.empty() && line.back() == '\\') {
      joined += line.substr(0, line.size() - 1) + " ";
      continue;
    }
    joined += line;
    std::istringstream words(joined);
    Instruction i;
    words >> i.keyword;
    std::getline(words >> std::ws, i.args);
    out.push_back(i);
    joined.clear();
  }
  return out;
}

// Instructions of the last stage (the image that is shipped).
std::vector<Instruction> runtimeStage() {
  std::vector<Instruction> all = dockerfile(), last;
  for (const Instruction& i : all) {
    if (i.keyword == "FROM") last.clear();
    last.push_back(i);
  }
  return last;
}

std::map<std::string, std::string> dockerfileEnv() {
  std::map<std::string, std::string> env;
  const std::regex pair(R"(([A-Za-z_][A-Za-z0-9_]*)=(\S+))");
  for (const Instruction& i : runtimeStage()) {
    if (i.keyword != "ENV") continue;
    for (std::sregex_iterator it(i.args.begin(), i.args.end(), pair), end; it != end; ++it)
      env[(*it)[1]] = (*it)[2];
  }
  return env;
}

// Probe URLs inside commands ("http://127.0.0.1:8080/livez" or ":${FA_PORT}/livez"): {port text, path}.
std::vector<std::pair<std::string, std::string>> urlsIn(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::regex url(R"(http://127\.0\.0\.1:(\$\{FA_PORT\}|[0-9]+)(/[A-Za-z0-9_/.-]*))");
  for (std::sregex_iterator it(text.begin(), text.end(), url), end; it != end; ++it)
    out.emplace_back((*it)[1], (*it)[2]);
  return out;
}

std::string runCapture(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + command);
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  pclose(p);
  return out;
}

std::set<std::string> variablesOf(const std::string& binary) {
  const std::string help = runCapture(binary + " --help 2>&1");
  std::set<std::string> vars;
  const std::regex var(R"(\bFA_[A-Z0-9_]+\b)");
  for (std::sregex_iterator it(help.begin(), help.end(), var), end; it != end; ++it) vars.insert(it->str());
  return vars;
}

std::set<std::string> serverVariables() { return variablesOf(FA_SERVER_BIN); }

// fa-server started with exactly the given environment (plus PATH) and no flags (tests/common/fa_server.hpp).
fa_test::FaServerOptions environmentOnly(const std::map<std::string, std::string>& env) {
  fa_test::FaServerOptions o;
  o.binary = FA_SERVER_BIN;
  o.defaults = false;
  o.clean_env = true;
  o.env.assign(env.begin(), env.end());
  return o;
}

TEST(DockerManifests, KustomizationListsEveryManifest) {
  const YAML::Node k = YAML::LoadFile((kDocker / "k8s" / "kustomization.yaml").string());
  std::set<std::string> listed;
  for (const YAML::Node& r : k["resources"]) listed.insert(r.as<std::string>());
  std::set<std::string> present;
  for (const auto& entry : fs::directory_iterator(kDocker / "k8s")) {
    if (entry.path().extension() == ".yaml" && entry.path().filename() != "kustomization.yaml")
      present.insert(entry.path().filename().string());
  }
  EXPECT_EQ(listed, present);
  std::set<std::string> kinds;
  for (const YAML::Node& doc : k8sDocuments()) {
    ASSERT_TRUE(doc["apiVersion"] && doc["kind"] && doc["metadata"]["name"]);
    kinds.insert(doc["kind"].as<std::string>());
  }
  for (const char* kind : {"Deployment", "Service", "HorizontalPodAutoscaler", "PodDisruptionBudget"})
    EXPECT_TRUE(kinds.count(kind)) << kind;
}

TEST(DockerManifests, DeploymentPortsProbesAndEnvAgree) {
  const YAML::Node d = ofKind("Deployment");
  const YAML::Node c = serverContainer(d);
  const auto env = containerEnv(c);
  ASSERT_TRUE(env.count("FA_PORT"));
  EXPECT_EQ(env.at("FA_HOST"), "0.0.0.0") << "a pod must listen on its pod IP, not loopback";
  const int port = std::stoi(env.at("FA_PORT"));
  EXPECT_EQ(namedPort(c, YAML::Node("http")), port);
  EXPECT_EQ(c["readinessProbe"]["httpGet"]["path"].as<std::string>(), "/readyz");
  EXPECT_EQ(c["livenessProbe"]["httpGet"]["path"].as<std::string>(), "/livez");
  for (const char* probe : {"readinessProbe", "livenessProbe", "startupProbe"}) {
    if (!c[probe]) continue;
    EXPECT_EQ(namedPort(c, c[probe]["httpGet"]["port"]), port) << probe;
  }
  // The Dockerfile's defaults are the same port and a maps folder the Deployment mounts.
  const auto image = dockerfileEnv();
  EXPECT_EQ(image.at("FA_PORT"), env.at("FA_PORT"));
  std::set<std::string> mounts;
  for (const YAML::Node& m : c["volumeMounts"]) mounts.insert(m["mountPath"].as<std::string>());
  const std::string maps = env.count("FA_MAPS") ? env.at("FA_MAPS") : image.at("FA_MAPS");
  EXPECT_TRUE(mounts.count(maps)) << "maps folder " << maps << " is not mounted";
}

TEST(DockerManifests, ServiceAndHpaTargetTheDeployment) {
  const YAML::Node d = ofKind("Deployment");
  const YAML::Node labels = d["spec"]["template"]["metadata"]["labels"];
  const YAML::Node svc = ofKind("Service");
  for (const auto& kv : svc["spec"]["selector"])
    EXPECT_EQ(labels[kv.first.as<std::string>()].as<std::string>(""), kv.second.as<std::string>())
        << kv.first;
  for (const auto& kv : d["spec"]["selector"]["matchLabels"])
    EXPECT_EQ(labels[kv.first.as<std::string>()].as<std::string>(""), kv.second.as<std::string>())
        << kv.first;
  const YAML::Node c = serverContainer(d);
  for (const YAML::Node& p : svc["spec"]["ports"]) EXPECT_EQ(namedPort(c, p["targetPort"]), 8080);

  const YAML::Node hpa = ofKind("HorizontalPodAutoscaler");
  EXPECT_EQ(hpa["apiVersion"].as<std::string>(), "autoscaling/v2");
  EXPECT_EQ(hpa["spec"]["scaleTargetRef"]["kind"].as<std::string>(), "Deployment");
  EXPECT_EQ(hpa["spec"]["scaleTargetRef"]["name"].as<std::string>(), d["metadata"]["name"].as<std::string>());
  EXPECT_LE(hpa["spec"]["minReplicas"].as<int>(), hpa["spec"]["maxReplicas"].as<int>());
  bool cpu = false;
  for (const YAML::Node& m : hpa["spec"]["metrics"])
    cpu = cpu ||
          (m["type"].as<std::string>() == "Resource" && m["resource"]["name"].as<std::string>() == "cpu");
  EXPECT_TRUE(cpu);
  // Utilisation is relative to the request: without a CPU request the HPA cannot scale.
  EXPECT_TRUE(c["resources"]["requests"]["cpu"]);

  const YAML::Node pdb = ofKind("PodDisruptionBudget");
  for (const auto& kv : pdb["spec"]["selector"]["matchLabels"])
    EXPECT_EQ(labels[kv.first.as<std::string>()].as<std::string>(""), kv.second.as<std::string>())
        << kv.first;
  EXPECT_LT(pdb["spec"]["minAvailable"].as<int>(), hpa["spec"]["minReplicas"].as<int>())
      << "a PDB as large as the minimum replica count blocks every drain";
}

TEST(DockerManifests, ResourcesGraceAndSecurity) {
  const YAML::Node d = ofKind("Deployment");
  const YAML::Node pod = d["spec"]["template"]["spec"];
  const YAML::Node c = serverContainer(d);
  const auto env = containerEnv(c);
  const YAML::Node res = c["resources"];
  EXPECT_LE(cpuOf(res["requests"]["cpu"].as<std::string>()), cpuOf(res["limits"]["cpu"].as<std::string>()));
  EXPECT_LE(mebibytesOf(res["requests"]["memory"].as<std::string>()),
            mebibytesOf(res["limits"]["memory"].as<std::string>()));
  // One planner thread per CPU of the limit (hardware_concurrency() would see the node), and a map cache that
  // leaves room under the memory limit.
  ASSERT_TRUE(env.count("FA_THREADS"));
  EXPECT_GE(std::stoi(env.at("FA_THREADS")), 1);
  EXPECT_LE(std::stoi(env.at("FA_THREADS")), cpuOf(res["limits"]["cpu"].as<std::string>()));
  EXPECT_LT(std::stod(env.at("FA_MAP_CACHE_MB")),
            0.75 * mebibytesOf(res["limits"]["memory"].as<std::string>()));

  // preStop sleeps while the endpoints drop the pod, then SIGTERM must have its 5 s to finish in-flight
  // plans.
  const YAML::Node pre = c["lifecycle"]["preStop"]["exec"]["command"];
  ASSERT_TRUE(pre && pre.size() >= 2);
  EXPECT_EQ(pre[pre.size() - 2].as<std::string>(), "sleep");
  const int sleep_s = pre[pre.size() - 1].as<int>();
  EXPECT_GE(sleep_s, 1);
  EXPECT_GE(pod["terminationGracePeriodSeconds"].as<int>(), sleep_s + 5);
  // The preStop command is a program the image has (busybox from the Dockerfile's build stage).
  EXPECT_NE(readFile(kDocker / "stage-runtime.sh").find("/usr/bin/busybox"), std::string::npos);
  EXPECT_EQ(pre[0].as<std::string>(), "/usr/bin/busybox");

  EXPECT_TRUE(pod["securityContext"]["runAsNonRoot"].as<bool>());
  std::string user;
  for (const Instruction& i : runtimeStage())
    if (i.keyword == "USER") user = i.args;
  EXPECT_EQ(pod["securityContext"]["runAsUser"].as<std::string>(), user.substr(0, user.find(':')));
  EXPECT_FALSE(c["securityContext"]["allowPrivilegeEscalation"].as<bool>());
  EXPECT_TRUE(c["securityContext"]["readOnlyRootFilesystem"].as<bool>());
  std::set<std::string> volumes, mounted;
  for (const YAML::Node& v : pod["volumes"]) volumes.insert(v["name"].as<std::string>());
  for (const YAML::Node& m : c["volumeMounts"]) {
    mounted.insert(m["mountPath"].as<std::string>());
    EXPECT_TRUE(volumes.count(m["name"].as<std::string>())) << m["name"];
  }
  EXPECT_TRUE(mounted.count("/tmp")) << "a read-only root needs a writable /tmp";
}

TEST(DockerManifests, ComposeMatchesImage) {
  const YAML::Node compose = YAML::LoadFile((kDocker / "compose.yaml").string());
  const YAML::Node s = compose["services"]["fa-server"];
  ASSERT_TRUE(s);
  const YAML::Node env = s["environment"];
  const std::string port = env["FA_PORT"].as<std::string>(dockerfileEnv().at("FA_PORT"));
  bool published = false;
  for (const YAML::Node& p : s["ports"]) {
    const std::string spec = p.as<std::string>();
    EXPECT_TRUE(spec.starts_with("127.0.0.1:")) << "published on every interface: " << spec;
    published = published || spec.ends_with(":" + port);
  }
  EXPECT_TRUE(published) << "no published port maps to container port " << port;
  bool maps_volume = false;
  const std::string maps = env["FA_MAPS"].as<std::string>(dockerfileEnv().at("FA_MAPS"));
  for (const YAML::Node& v : s["volumes"])
    maps_volume = maps_volume || v.as<std::string>().ends_with(":" + maps);
  EXPECT_TRUE(maps_volume);
  std::string test;
  for (const YAML::Node& t : s["healthcheck"]["test"]) test += t.as<std::string>() + " ";
  const auto urls = urlsIn(test);
  ASSERT_EQ(urls.size(), 1u) << test;
  EXPECT_EQ(urls[0].first, port);
  EXPECT_TRUE(fs::exists(kDocker / compose["services"]["fa-server"]["build"]["context"].as<std::string>() /
                         s["build"]["dockerfile"].as<std::string>()));
}

TEST(DockerManifests, ComposeBridgeRunsTheImagesBridgeAgainstThePublishedServer) {
  const YAML::Node compose = YAML::LoadFile((kDocker / "compose.yaml").string());
  const YAML::Node s = compose["services"]["fa-server"];
  const YAML::Node b = compose["services"]["fa-bridge"];
  ASSERT_TRUE(b) << "compose.yaml has no fa-bridge service";
  EXPECT_EQ(b["image"].as<std::string>(), s["image"].as<std::string>())
      << "the bridge ships in the server's image";
  ASSERT_TRUE(b["entrypoint"].IsSequence());
  EXPECT_EQ(b["entrypoint"][0].as<std::string>(), "/usr/local/bin/fa-bridge");
  // The Dockerfile builds and stages that binary.
  bool staged = false;
  for (const Instruction& i : dockerfile())
    staged = staged || (i.keyword == "RUN" && i.args.find("stage-runtime") != std::string::npos &&
                        i.args.find("/fa-bridge") != std::string::npos);
  EXPECT_TRUE(staged) << "the Dockerfile does not stage fa-bridge";
  EXPECT_EQ(b["depends_on"]["fa-server"]["condition"].as<std::string>(), "service_healthy");
  // Host network: FA_SERVER must be the port fa-server publishes on the host.
  EXPECT_EQ(b["network_mode"].as<std::string>(""), "host");
  const std::string url = b["environment"]["FA_SERVER"].as<std::string>();
  bool matches = false;
  for (const YAML::Node& p : s["ports"]) {
    const std::string spec = p.as<std::string>();  // 127.0.0.1:HOST:CONTAINER
    const std::string host_part = spec.substr(0, spec.rfind(':'));
    matches = matches || url == "http://" + host_part;
  }
  EXPECT_TRUE(matches) << url << " is not a port fa-server publishes";
  // Every variable is one the real fa-bridge reads.
  const std::set<std::string> known = variablesOf(FA_BRIDGE_BIN);
  ASSERT_TRUE(known.count("FA_BRIDGE_ADAPTER")) << "fa-bridge --help lists no FA_BRIDGE_ADAPTER";
  for (const auto& kv : b["environment"])
    EXPECT_TRUE(known.count(kv.first.as<std::string>())) << kv.first << " is not read by fa-bridge";
  EXPECT_EQ(b["environment"]["FA_BRIDGE_ADAPTER"].as<std::string>(), "udp");
}

// The ROS 2 bridge (compose profile "ros2"): the image's fa-bridge in its ros2 mode on the host's network
// (DDS discovery is multicast), built into the image (-DFA_ROS2=ON), reading only variables it or Cyclone
// knows.
TEST(DockerManifests, ComposeRos2BridgeIsTheImagesBridgeOnTheHostNetwork) {
  const YAML::Node compose = YAML::LoadFile((kDocker / "compose.yaml").string());
  const YAML::Node b = compose["services"]["fa-bridge-ros2"];
  ASSERT_TRUE(b) << "compose.yaml has no fa-bridge-ros2 service";
  EXPECT_EQ(b["image"].as<std::string>(), compose["services"]["fa-server"]["image"].as<std::string>());
  EXPECT_EQ(b["entrypoint"][0].as<std::string>(), "/usr/local/bin/fa-bridge");
  EXPECT_EQ(b["network_mode"].as<std::string>(""), "host");
  EXPECT_EQ(b["profiles"][0].as<std::string>(""), "ros2")
      << "only with --profile ros2, not next to the UDP bridge";
  EXPECT_EQ(b["environment"]["FA_BRIDGE_ADAPTER"].as<std::string>(), "ros2");
  std::set<std::string> known = variablesOf(FA_BRIDGE_BIN);
  const bool domain = runCapture(std::string(FA_BRIDGE_BIN) + " --help 2>&1").find("(Env:ROS_DOMAIN_ID)") !=
                      std::string::npos;
  ASSERT_TRUE(domain) << "fa-bridge --help lists no ROS_DOMAIN_ID (built without FA_ROS2?)";
  known.insert("ROS_DOMAIN_ID");
  for (const auto& kv : b["environment"]) {
    const std::string k = kv.first.as<std::string>();
    EXPECT_TRUE(known.count(k) || k == "CYCLONEDDS_URI")
        << k << " is read neither by fa-bridge nor by Cyclone DDS";
  }
  bool ros2 = false;
  for (const Instruction& i : dockerfile())
    ros2 = ros2 || (i.keyword == "RUN" && i.args.find("-DFA_ROS2=ON") != std::string::npos);
  EXPECT_TRUE(ros2) << "the Dockerfile does not build the ros2 mode";
}

TEST(DockerManifests, DockerfileDeclaresPortUserVolumeHealthcheck) {
  std::map<std::string, std::string> last;
  for (const Instruction& i : runtimeStage()) last[i.keyword] = i.args;
  const auto env = dockerfileEnv();
  EXPECT_EQ(last["EXPOSE"], env.at("FA_PORT"));
  EXPECT_EQ(env.at("FA_HOST"), "0.0.0.0");
  ASSERT_TRUE(std::regex_match(last["USER"], std::regex("[0-9]+(:[0-9]+)?")))
      << "USER must be numeric (runAsNonRoot)";
  EXPECT_NE(std::stoi(last["USER"]), 0);
  EXPECT_NE(last["VOLUME"].find("\"" + env.at("FA_MAPS") + "\""), std::string::npos);
  EXPECT_NE(last["ENTRYPOINT"].find("fa-server"), std::string::npos);
  const auto urls = urlsIn(last["HEALTHCHECK"]);
  ASSERT_EQ(urls.size(), 1u) << last["HEALTHCHECK"];
  EXPECT_EQ(urls[0].first, "${FA_PORT}");
  EXPECT_EQ(urls[0].second, "/livez");
  EXPECT_EQ(last["FROM"], "scratch AS runtime");
}

TEST(DockerManifests, EveryFaVariableIsAServerFlag) {
  const std::set<std::string> known = serverVariables();
  ASSERT_TRUE(known.count("FA_PORT")) << "fa-server --help lists no FA_PORT";
  std::set<std::string> used;
  for (const auto& [k, v] : dockerfileEnv())
    if (k.starts_with("FA_")) used.insert(k);
  for (const auto& [k, v] : containerEnv(serverContainer(ofKind("Deployment")))) used.insert(k);
  for (const auto& kv :
       YAML::LoadFile((kDocker / "compose.yaml").string())["services"]["fa-server"]["environment"])
    used.insert(kv.first.as<std::string>());
  for (const std::string& v : used) EXPECT_TRUE(known.count(v)) << v << " is not read by fa-server";
}

TEST(DockerManifests, ProbePathsAnswerFromTheRealServer) {
  // The Deployment's own environment, with the loopback address, a free port and the example maps standing in
  // for the ConfigMap.
  auto env = containerEnv(serverContainer(ofKind("Deployment")));
  const int port = fa_test::freePort();
  env["FA_HOST"] = "127.0.0.1";
  env["FA_PORT"] = std::to_string(port);
  env["FA_MAPS"] = (kSource / "examples" / "maps").string();
  const fs::path dir = fs::temp_directory_path() / ("docker_tests_" + std::to_string(getpid()));
  fs::create_directories(dir);
  if (env.count("FA_WRITE_TOKEN_FILE")) {  // the Secret's file, stood in for like the ConfigMap
    std::ofstream(dir / "token") << "stand-in-for-the-secret\n";
    env["FA_WRITE_TOKEN_FILE"] = (dir / "token").string();
  }
  fa_test::FaServer server(dir, environmentOnly(env));
  ASSERT_TRUE(server.ready()) << server.log();
  ASSERT_EQ(server.port(), port) << server.log();
  httplib::Client client("127.0.0.1", port);
  client.set_connection_timeout(std::chrono::seconds(1));

  std::set<std::string> paths;
  const YAML::Node c = serverContainer(ofKind("Deployment"));
  for (const char* probe : {"readinessProbe", "livenessProbe", "startupProbe"})
    if (c[probe]) paths.insert(c[probe]["httpGet"]["path"].as<std::string>());
  std::string health;
  for (const YAML::Node& t :
       YAML::LoadFile((kDocker / "compose.yaml").string())["services"]["fa-server"]["healthcheck"]["test"])
    health += t.as<std::string>() + " ";
  for (const Instruction& i : runtimeStage())
    if (i.keyword == "HEALTHCHECK") health += i.args;
  for (const auto& [p, path] : urlsIn(health)) paths.insert(path);
  ASSERT_GE(paths.size(), 2u);
  for (const std::string& path : paths) {
    const auto r = client.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 200) << path;
  }
  const auto missing = client.Get("/no-such-probe");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404) << "the server answers 200 to any path: the checks above prove nothing";

  // What the preStop + grace period rely on: SIGTERM ends the server cleanly within 5 s.
  EXPECT_EQ(server.stop(SIGTERM, std::chrono::seconds(5)), 0) << server.log();
}

// Writes need a credential: the Deployment reads the token from a Secret's file; nothing opens writes to
// anyone.
TEST(DockerManifests, TheWriteTokenComesFromASecretAndNothingAllowsAnonymousWrites) {
  const YAML::Node d = ofKind("Deployment");
  const YAML::Node c = serverContainer(d);
  const auto env = containerEnv(c);
  ASSERT_TRUE(env.count("FA_WRITE_TOKEN_FILE")) << "the Deployment sets no write token file";
  const std::string file = env.at("FA_WRITE_TOKEN_FILE");
  std::string volume;
  for (const YAML::Node& m : c["volumeMounts"]) {
    const std::string path = m["mountPath"].as<std::string>();
    if (file.rfind(path + "/", 0) == 0) volume = m["name"].as<std::string>();
  }
  ASSERT_FALSE(volume.empty()) << file << " is on no mounted volume";
  bool secret = false;
  for (const YAML::Node& v : d["spec"]["template"]["spec"]["volumes"])
    if (v["name"].as<std::string>() == volume && v["secret"])
      secret = !v["secret"]["secretName"].as<std::string>().empty();
  EXPECT_TRUE(secret) << "the token's volume " << volume << " is not a Secret";
  EXPECT_FALSE(env.count("FA_ALLOW_ANONYMOUS_WRITES"));
  EXPECT_FALSE(dockerfileEnv().count("FA_ALLOW_ANONYMOUS_WRITES"));
  for (const auto& kv :
       YAML::LoadFile((kDocker / "compose.yaml").string())["services"]["fa-server"]["environment"])
    EXPECT_NE(kv.first.as<std::string>(), "FA_ALLOW_ANONYMOUS_WRITES");
  for (const char* f : {"Dockerfile", "compose.yaml", "k8s/deployment.yaml"})
    EXPECT_EQ(readFile(kDocker / f).find("--allow-anonymous-writes"), std::string::npos) << f;
}

TEST(DockerManifests, ProbePathsAreInOpenApi) {
  const fs::path openapi = kSource / "schemas" / "openapi.yaml";
  if (!fs::exists(openapi)) GTEST_SKIP() << "schemas/openapi.yaml not written yet";
  const YAML::Node paths = YAML::LoadFile(openapi.string())["paths"];
  for (const char* path : {"/livez", "/readyz", "/metrics"})
    EXPECT_TRUE(paths[path] && paths[path]["get"]) << path << " missing from openapi.yaml";
}

}  // namespace
