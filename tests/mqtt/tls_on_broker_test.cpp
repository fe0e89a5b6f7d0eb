// [mqtt] over TLS with a client certificate (docs/mqtt.md): Debian's
// mosquitto with a second listener that requires TLS and a certificate of a
// test CA made here with openssl; the supervisor reads on the plain
// listener of the same broker. A controller that trusts another CA reaches
// nothing: the certificate is really checked.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <thread>

#include "broker_rig.hpp"

using namespace ovicut::test;
using namespace std::chrono_literals;

namespace {

const std::string kPrefix = "plant1/lamb/line2/cell3/";

bool run(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()) == 0; }

// A CA, a server certificate for 127.0.0.1 and a client certificate, in dir.
bool make_certificates(const std::string& dir, const std::string& ca) {
  const std::string d = "'" + dir + "'";
  std::ofstream(dir + "/san.ext") << "subjectAltName=IP:127.0.0.1\n";
  return run("openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=" + ca + " -keyout " + d + "/" + ca +
             ".key -out " + d + "/" + ca + ".crt") &&
         run("openssl req -newkey rsa:2048 -nodes -subj /CN=127.0.0.1 -keyout " + d + "/server.key -out " + d +
             "/server.csr") &&
         run("openssl x509 -req -days 2 -in " + d + "/server.csr -CA " + d + "/" + ca + ".crt -CAkey " + d + "/" + ca +
             ".key -CAcreateserial -extfile " + d + "/san.ext -out " + d + "/server.crt") &&
         run("openssl req -newkey rsa:2048 -nodes -subj /CN=ovicut-cell3 -keyout " + d + "/client.key -out " + d +
             "/client.csr") &&
         run("openssl x509 -req -days 2 -in " + d + "/client.csr -CA " + d + "/" + ca + ".crt -CAkey " + d + "/" + ca +
             ".key -CAcreateserial -out " + d + "/client.crt");
}

std::size_t cycles_on(Subscriber& sup) { return sup.on(kPrefix + "cycles").size(); }

}  // namespace

TEST(MqttTls, CycleRecordsArriveOverTlsWithAClientCertificate) {
  if (mosquitto_binary().empty() || !run("command -v openssl")) {
    if (in_ci()) FAIL() << "mosquitto or openssl is not installed (scripts/setup.sh test installs them)";
    GTEST_SKIP() << "mosquitto or openssl is not installed";
  }
  const std::string dir = make_temp_dir("tls");
  ASSERT_TRUE(make_certificates(dir, "ovicut-test-ca"));
  const std::string other = make_temp_dir("tls-other");
  ASSERT_TRUE(make_certificates(other, "other-ca")) << "a second CA the broker does not use";
  const int plain = free_loopback_port(), tls = free_loopback_port();
  Broker broker(make_temp_dir("tls-broker"), plain);
  broker.set_extra_config("listener " + std::to_string(tls) + " 127.0.0.1\n" + "cafile " + dir +
                          "/ovicut-test-ca.crt\ncertfile " + dir + "/server.crt\nkeyfile " + dir +
                          "/server.key\nrequire_certificate true\n");
  ASSERT_TRUE(broker.start());
  Subscriber sup(plain, "supervisor-tls", kPrefix + "#", true);
  ASSERT_TRUE(sup.start());
  std::this_thread::sleep_for(200ms);  // subscribed

  auto sim = [&](const std::string& name, const std::string& ca) {
    const std::string run_dir = make_temp_dir(name);
    std::ofstream(run_dir + "/cell.toml")
        << sim_config_with_mqtt(tls, "ca_file = \"" + ca + "\"\ncert_file = \"" + dir + "/client.crt\"\nkey_file = \"" +
                                         dir + "/client.key\"\n");
    Child c;
    EXPECT_TRUE(c.start(
        {OVICUT_BINARY, "sim", "--config", run_dir + "/cell.toml", "--carcasses", "1", "--out", run_dir + "/out"},
        run_dir + "/sim.log"));
    EXPECT_EQ(c.wait(180s), 0) << slurp(run_dir + "/sim.log");
  };
  // Trusting another CA: the broker's certificate is refused, nothing arrives.
  sim("tls-wrong-ca", other + "/other-ca.crt");
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(cycles_on(sup), 0u) << "a controller that cannot verify the broker must not publish to it";
  // The right CA and a client certificate: the carcass's record arrives.
  sim("tls-right-ca", dir + "/ovicut-test-ca.crt");
  ASSERT_TRUE(sup.wait_for([&](const std::vector<Message>&) { return cycles_on(sup) >= 1; }, 10s));
  const auto c = sup.on(kPrefix + "cycles").front().json();
  EXPECT_EQ(c["carcass_id"], 1) << c.dump();
  EXPECT_EQ(c["result"], "completed");
}
