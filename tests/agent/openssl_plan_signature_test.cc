// Origin authenticity of plans (agent/plan_signature.h over OpenSSL, keys from dnmpc-keys):
// what the origin signed verifies, through relays; a changed plan, another origin's claim, a
// missing signature or a key of another keystore does not, and AgentCore drops those as
// "bad_signature" before they are used or relayed.
#include "agent/openssl_plan_signature.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "agent/agent_core.h"
#include "common/ipopt/ipopt_solver.h"
#include "common/settings/scenario_yaml.h"
#include "tools/keys/keystore.h"

namespace dnmpc {
namespace {

namespace fs = std::filesystem;

ScenarioSettings paperWeak() {
  const char* root = std::getenv("DNMPC_SOURCE_DIR");
  return loadScenarioFile(std::string(root != nullptr ? root : ".") + "/scenarios/paper_weak.yaml");
}

// A keystore of paper_weak for this test process, removed at exit.
struct TestKeystore {
  explicit TestKeystore(const std::string& name)
      : path("/tmp/dnmpc_plan_signature_" + name + "_" + std::to_string(::getpid())) {
    fs::remove_all(path);
    KeystoreOptions options;
    options.quiet = true;
    createKeystore(path, keystoreIdentities(paperWeak()), options);
  }
  ~TestKeystore() { fs::remove_all(path); }
  std::string path;
};

const std::string& keystore() {
  static const TestKeystore shared("main");
  return shared.path;
}

TrajectoryPacket plan(int origin) {
  TrajectoryPacket packet;
  packet.origin_id = packet.sender_id = origin;
  packet.sequence = 17;
  packet.sent_ns = 1'700'000'000;
  packet.trajectory.stamp_ns = 1'700'000'000;
  packet.trajectory.sample_time_s = 0.1;
  packet.trajectory.horizon_steps = 50;
  packet.trajectory.codec = CodecKind::kChebyshev;
  packet.trajectory.payload.assign(84, 0.25f);
  packet.trajectory.error_bound_m = 0.01f;
  return packet;
}

const std::vector<int> kAgents = {1, 2, 3, 4, 5};

TEST(PlanSignature, WhatTheOriginSignedVerifiesAlsoAfterARelay) {
  auto signer = makeKeystoreSigner(keystore(), 1);
  auto verifier = makeKeystoreVerifier(keystore(), kAgents);
  TrajectoryPacket packet = plan(1);
  packet.signature = signer->sign(packet);
  EXPECT_GE(packet.signature.size(), 64u);
  EXPECT_LE(packet.signature.size(), 80u);  // the IDL's bound (DER ECDSA P-256: <= 72)
  EXPECT_TRUE(verifier->verify(packet));
  // A relay changes who sent it, the hop count and the send time: still the origin's plan.
  TrajectoryPacket relayed = packet;
  relayed.sender_id = 2;
  relayed.hop_count = 1;
  relayed.sent_ns += 100'000'000;
  EXPECT_TRUE(verifier->verify(relayed));
}

TEST(PlanSignature, AChangedPlanAnotherOriginsClaimOrNoSignatureDoNotVerify) {
  auto signer1 = makeKeystoreSigner(keystore(), 1);
  auto signer3 = makeKeystoreSigner(keystore(), 3);
  auto verifier = makeKeystoreVerifier(keystore(), kAgents);
  TrajectoryPacket genuine = plan(1);
  genuine.signature = signer1->sign(genuine);
  auto changed = [&](auto change) {
    TrajectoryPacket copy = genuine;
    change(&copy);
    return verifier->verify(copy);
  };
  EXPECT_FALSE(changed([](TrajectoryPacket* p) { p->trajectory.payload[40] += 1e-3f; }));
  EXPECT_FALSE(changed([](TrajectoryPacket* p) { p->trajectory.payload.push_back(0.0f); }));
  EXPECT_FALSE(changed([](TrajectoryPacket* p) { p->trajectory.stamp_ns += 1; }));
  EXPECT_FALSE(changed([](TrajectoryPacket* p) { p->sequence += 1'000'000; }));
  EXPECT_FALSE(changed([](TrajectoryPacket* p) { p->trajectory.error_bound_m = 0.0f; }));
  EXPECT_FALSE(changed([](TrajectoryPacket* p) { p->origin_id = 2; }));
  EXPECT_FALSE(changed([](TrajectoryPacket* p) { p->signature.clear(); }));
  EXPECT_FALSE(changed([](TrajectoryPacket* p) { p->signature[10] ^= 0x01; }));
  // Agent 3 (certified) claims to be the leader: its key is not the leader's.
  TrajectoryPacket claim = plan(1);
  claim.sender_id = 3;
  claim.signature = signer3->sign(claim);
  EXPECT_FALSE(verifier->verify(claim));
  // An origin the verifier was not given never verifies.
  TrajectoryPacket unknown = plan(9);
  unknown.signature = signer1->sign(unknown);
  EXPECT_FALSE(verifier->verify(unknown));
}

TEST(PlanSignature, KeysOfAnotherKeystoreAreRefused) {
  const TestKeystore other("other");
  auto foreign = makeKeystoreSigner(other.path, 1);
  auto verifier = makeKeystoreVerifier(keystore(), kAgents);
  TrajectoryPacket packet = plan(1);
  packet.signature = foreign->sign(packet);
  EXPECT_FALSE(verifier->verify(packet));
  // A certificate of another identity CA planted in this keystore is named.
  const std::string mixed = keystore() + "_mixed";
  fs::remove_all(mixed);
  fs::copy(keystore(), mixed, fs::copy_options::recursive);
  fs::copy_file(other.path + "/agent_4/cert.pem", mixed + "/agent_4/cert.pem",
                fs::copy_options::overwrite_existing);
  try {
    makeKeystoreVerifier(mixed, kAgents);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(mixed + "/agent_4/cert.pem is not signed by"),
              std::string::npos)
        << error.what();
  }
  // And a certificate that names another agent.
  fs::copy_file(mixed + "/agent_5/cert.pem", mixed + "/agent_4/cert.pem",
                fs::copy_options::overwrite_existing);
  try {
    makeKeystoreVerifier(mixed, kAgents);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("expected 'dnmpc agent_4'"), std::string::npos)
        << error.what();
  }
  fs::remove_all(mixed);
}

// AgentCore with signatures: its own plans go out signed, a genuine signed plan is accepted
// (and relayed with its signature), a forged or altered one is dropped as bad_signature.
TEST(PlanSignature, AgentCoreSignsItsPlansAndDropsTheUnverified) {
  const ScenarioSettings scenario = paperWeak();
  AgentCore leader(scenario, 1, std::make_unique<IpoptSolver>());
  AgentCore relay(scenario, 2, std::make_unique<IpoptSolver>());
  leader.setPlanSignatures(makeKeystoreSigner(keystore(), 1),
                           makeKeystoreVerifier(keystore(), kAgents));
  relay.setPlanSignatures(makeKeystoreSigner(keystore(), 2),
                          makeKeystoreVerifier(keystore(), kAgents));
  AgentStepOutput sent;
  leader.step(0, 0, scenario.agents[0].initial_state, &sent);
  ASSERT_EQ(sent.outgoing.size(), 1u);
  const TrajectoryPacket genuine = sent.outgoing[0];
  EXPECT_FALSE(genuine.signature.empty());

  TrajectoryPacket altered = genuine;
  altered.trajectory.payload[0] += 0.5f;
  altered.sequence += 1;
  AgentStepOutput received;
  relay.receive({altered, genuine}, 100'000'000, &received);
  ASSERT_GE(received.events.size(), 2u);
  EXPECT_EQ(received.events[0].kind, PacketEventKind::kDropped);
  EXPECT_EQ(received.events[0].reason, "bad_signature");
  EXPECT_EQ(received.events[1].kind, PacketEventKind::kAccepted);
  // Agent 2 relays the leader's plan to 4: the same signature goes with it.
  ASSERT_EQ(received.outgoing.size(), 1u);
  EXPECT_EQ(received.outgoing[0].signature, genuine.signature);
  EXPECT_EQ(received.outgoing[0].hop_count, 1);
}

}  // namespace
}  // namespace dnmpc
