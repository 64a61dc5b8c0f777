// deploy/cyclonedds/cluster.xml is a valid Cyclone config once its variables are set, and refuses to
// expand when they are not. Only loopback values are ever substituted here (lo, 127.0.0.1).
#include <dds/ddsrt/environ.h>
#include <dds/ddsrt/heap.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "common/dds/participant.hpp"

namespace surveyor::dds {
namespace {

std::string cluster_xml_path() { return SURVEYOR_CLUSTER_XML; }

// The file without its XML comments (Cyclone expands element and attribute values, never comments).
std::string read_config(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  for (std::size_t open; (open = text.find("<!--")) != std::string::npos;) {
    const std::size_t close = text.find("-->", open);
    text.erase(open, close == std::string::npos ? std::string::npos : close + 3 - open);
  }
  return text;
}

// Sets (or unsets, for nullopt) an environment variable for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) ::setenv(name, value->c_str(), 1);
    else ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// Cyclone's own expansion of config values (no DDS entity is created).
std::optional<std::string> cyclone_expand(const std::string& text) {
  char* expanded = ddsrt_expand_envvars(text.c_str(), 0);
  if (expanded == nullptr) return std::nullopt;
  std::string out(expanded);
  ddsrt_free(expanded);
  return out;
}

TEST(ClusterConfig, RefusesToExpandWithoutInterfaceOrPeer) {
  const std::string xml = read_config(cluster_xml_path());
  ASSERT_FALSE(xml.empty()) << cluster_xml_path();
  {
    const ScopedEnv iface("SURVEYOR_DDS_INTERFACE", std::nullopt);
    const ScopedEnv peer("SURVEYOR_DDS_PEER", "127.0.0.1");
    EXPECT_FALSE(cyclone_expand(xml).has_value());
  }
  {
    const ScopedEnv iface("SURVEYOR_DDS_INTERFACE", "lo");
    const ScopedEnv peer("SURVEYOR_DDS_PEER", std::nullopt);
    EXPECT_FALSE(cyclone_expand(xml).has_value());
  }
}

TEST(ClusterConfig, StartsAParticipantWhenPointedAtLoopback) {
  const ScopedEnv iface("SURVEYOR_DDS_INTERFACE", "lo");
  const ScopedEnv peer("SURVEYOR_DDS_PEER", "127.0.0.1");
  const std::optional<std::string> expanded = cyclone_expand(read_config(cluster_xml_path()));
  ASSERT_TRUE(expanded.has_value());
  EXPECT_NE(expanded->find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(expanded->find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  ParticipantOptions options;
  options.domain = 44;  // a domain of its own, created from the cluster file
  options.config = "file://" + cluster_xml_path();
  const Participant participant(options);
  EXPECT_GT(participant.get(), 0);
}

}  // namespace
}  // namespace surveyor::dds
