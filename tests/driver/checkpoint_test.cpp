// The checkpoint file (driver/checkpoint.hpp): every field round-trips bit for bit, the checksum is
// FNV-1a 64 (its published test vectors), and no damaged file is ever accepted: every prefix is
// refused as truncated, and every single-byte change anywhere is refused (FNV-1a maps a change
// of one byte to a different hash, as each step is a bijection of the 64-bit state).
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "molsph/core/error.hpp"
#include "molsph/driver/checkpoint.hpp"

using namespace molsph;

namespace {

Checkpoint example() {
  Checkpoint c;
  c.molsph_version = "0.1.0";
  c.git_commit = "abcdef012345";
  c.scene = "elliptical-drop";
  c.formulation = "standard";
  c.integrator = "modified-euler";
  c.particles = 2;
  c.t = 0.1 + 0.2;  // not a short decimal: the bits must survive
  c.t_end = 0.008;
  c.next_output = 37;
  c.rhs_evaluations = 1234567890123L;
  c.integrator_state.stats = {700, 701, 3, 1.0 / 3.0};
  c.integrator_state.vectors = {{1.0, -0.0, std::numeric_limits<double>::denorm_min()}, {}};
  c.state = {1e300, -1e-300, 3.0, std::nextafter(1.0, 2.0), 5.0, 6.0, 7.0, 8.0, 9.0, 10.0};
  c.diagnostics = {0.5, -1.0};
  c.vtk_files = {{0.0, "vtk/particles_000000.vtp"}, {1e-4, "vtk/particles_000001.vtp"}};
  c.series = "t,a\n0,1\n";
  c.config = "# comment\nparticles = 2\n";
  c.options = {{"scene", "elliptical-drop"}, {"set", "particles=2"}, {"empty", ""}};
  c.integration_seconds = 12.5;
  c.ids = {1, 0};  // re-numbered (resort_every)
  c.resort_builds = 41;
  c.neighbour_reference = {0.25, -0.5, 1.0 / 3.0, 2.0};
  c.resorts = 3;
  return c;
}

bool refused(const std::string& bytes, const std::string& fragment) {
  try {
    (void)decode_checkpoint(bytes, "test");
  } catch (const InputError& e) {
    return std::string(e.what()).find(fragment) != std::string::npos;
  }
  return false;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(checkpoint_format)

BOOST_AUTO_TEST_CASE(fnv1a_test_vectors) {
  BOOST_TEST(fnv1a64("") == 0xcbf29ce484222325ULL);
  BOOST_TEST(fnv1a64("a") == 0xaf63dc4c8601ec8cULL);
  BOOST_TEST(fnv1a64("foobar") == 0x85944171f73967e8ULL);
}

BOOST_AUTO_TEST_CASE(round_trip_is_bit_exact) {
  const Checkpoint c = example();
  const std::string bytes = encode_checkpoint(c);
  BOOST_TEST(bytes.substr(0, 8) == "MOLSPHCK");
  const Checkpoint d = decode_checkpoint(bytes, "test");
  BOOST_TEST(d.molsph_version == c.molsph_version);
  BOOST_TEST(d.git_commit == c.git_commit);
  BOOST_TEST(d.scene == c.scene);
  BOOST_TEST(d.formulation == c.formulation);
  BOOST_TEST(d.integrator == c.integrator);
  BOOST_TEST(d.particles == c.particles);
  BOOST_TEST(std::memcmp(&d.t, &c.t, sizeof(double)) == 0);
  BOOST_TEST(d.t_end == c.t_end);
  BOOST_TEST(d.next_output == c.next_output);
  BOOST_TEST(d.rhs_evaluations == c.rhs_evaluations);
  BOOST_TEST(d.integrator_state.stats.steps == 700);
  BOOST_TEST(d.integrator_state.stats.rhs_evaluations == 701);
  BOOST_TEST(d.integrator_state.stats.rejected_steps == 3);
  BOOST_TEST(d.integrator_state.stats.last_dt == 1.0 / 3.0);
  BOOST_REQUIRE(d.integrator_state.vectors.size() == 2);
  BOOST_TEST(d.integrator_state.vectors[1].empty());
  BOOST_TEST(std::signbit(d.integrator_state.vectors[0][1]));  // -0.0 keeps its sign
  BOOST_TEST(d.integrator_state.vectors[0] == c.integrator_state.vectors[0], boost::test_tools::per_element());
  BOOST_TEST(d.state == c.state, boost::test_tools::per_element());
  BOOST_TEST(d.diagnostics == c.diagnostics, boost::test_tools::per_element());
  BOOST_REQUIRE(d.vtk_files.size() == 2);
  BOOST_TEST(d.vtk_files[1].first == 1e-4);
  BOOST_TEST(d.vtk_files[1].second == "vtk/particles_000001.vtp");
  BOOST_TEST(d.series == c.series);
  BOOST_TEST(d.config == c.config);
  BOOST_REQUIRE(d.options.size() == 3);
  BOOST_TEST(d.options[1].second == "particles=2");
  BOOST_TEST(d.options[2].second.empty());
  BOOST_TEST(d.integration_seconds == 12.5);
  BOOST_TEST(d.ids == c.ids);
  BOOST_TEST(d.resort_builds == 41);
  BOOST_TEST(d.neighbour_reference == c.neighbour_reference);
  BOOST_TEST(d.resorts == 3);
  BOOST_TEST(encode_checkpoint(d) == bytes);
}

BOOST_AUTO_TEST_CASE(every_prefix_is_refused_as_truncated) {
  const std::string bytes = encode_checkpoint(example());
  for (std::size_t n = 0; n < bytes.size(); ++n)
    BOOST_TEST(refused(bytes.substr(0, n), "is truncated"), "prefix of " << n << " bytes");
}

BOOST_AUTO_TEST_CASE(every_changed_byte_is_refused) {
  const std::string bytes = encode_checkpoint(example());
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    std::string damaged = bytes;
    damaged[k] = static_cast<char>(damaged[k] ^ 0x01);
    // Which message depends on the field hit (magic, byte-order marker, format, length, or the
    // checksum); each names the file and what is wrong.
    BOOST_TEST(refused(damaged, "test"), "byte " << k);
  }
  std::string longer = bytes + "x";
  BOOST_TEST(refused(longer, "more than its header announces"));
  std::string damaged = bytes;
  damaged[bytes.size() / 2] = static_cast<char>(damaged[bytes.size() / 2] ^ 0x40);
  BOOST_TEST(refused(damaged, "checksum mismatch"));
  BOOST_TEST(refused("MOLSPHC", "is truncated"));
  BOOST_TEST(refused("GIF89a and more bytes than a header", "is not a molsph checkpoint"));
}

BOOST_AUTO_TEST_SUITE_END()
