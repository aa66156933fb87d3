#include "molsph/core/mpi_world.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>

#ifdef MOLSPH_HAVE_MPI
#include <mpi.h>
#endif

namespace molsph::mpi {
namespace {

int world_rank = 0;
int world_size = 1;

#ifdef MOLSPH_HAVE_MPI
bool launched_by_mpi_launcher() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

bool active = false;  // MPI_Init was called here

int as_int(long n) {
  if (n < 0 || n > std::numeric_limits<int>::max())
    throw std::length_error("an MPI message of more than 2^31 - 1 values (split the run over more ranks)");
  return static_cast<int>(n);
}
// A fixed-size outcome record, so that one MPI_Gather carries every rank's.
constexpr int kMessageBytes = 480;
struct OutcomeRecord {
  int code;
  long particle;
  double seconds;
  char message[kMessageBytes];
};
#endif

}  // namespace

Session::Session(int& argc, char**& argv) {
#ifdef MOLSPH_HAVE_MPI
  if (launched_by_mpi_launcher()) {
    MPI_Init(&argc, &argv);
    active = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world_size);
  }
#else
  (void)argc;
  (void)argv;
#endif
}

Session::~Session() {
#ifdef MOLSPH_HAVE_MPI
  if (active) MPI_Finalize();
#endif
}

int launcher_size() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* s = std::getenv(v)) return std::max(1, std::atoi(s));
  return 1;
}

bool built_with_mpi() {
#ifdef MOLSPH_HAVE_MPI
  return true;
#else
  return false;
#endif
}

int rank() { return world_rank; }
int size() { return world_size; }

void abort(int code) {
#ifdef MOLSPH_HAVE_MPI
  if (active && world_size > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

#ifdef MOLSPH_HAVE_MPI
void send_command(Command c, double t) {
  double message[2] = {static_cast<double>(static_cast<int>(c)), t};
  MPI_Bcast(message, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
}

Command receive_command(double& t) {
  double message[2] = {0.0, 0.0};
  MPI_Bcast(message, 2, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  t = message[1];
  return static_cast<Command>(static_cast<int>(message[0]));
}

void broadcast(double* data, long n) { MPI_Bcast(data, as_int(n), MPI_DOUBLE, 0, MPI_COMM_WORLD); }

void gather(const double* send, long count, double* recv, const std::vector<long>& counts,
            const std::vector<long>& offsets) {
  if (world_rank == 0) {
    std::vector<int> c(counts.size()), o(offsets.size());
    for (std::size_t r = 0; r < counts.size(); ++r) {
      c[r] = as_int(counts[r]);
      o[r] = as_int(offsets[r]);
    }
    // Rank 0's own values: copied unless they are already in place.
    if (send != recv + offsets[0]) std::copy(send, send + count, recv + offsets[0]);
    MPI_Gatherv(MPI_IN_PLACE, 0, MPI_DOUBLE, recv, c.data(), o.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  } else {
    MPI_Gatherv(send, as_int(count), MPI_DOUBLE, nullptr, nullptr, nullptr, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  }
}

std::vector<Outcome> gather_outcomes(const Outcome& mine) {
  OutcomeRecord r{};
  r.code = mine.code;
  r.particle = mine.particle;
  r.seconds = mine.seconds;
  std::strncpy(r.message, mine.message.c_str(), kMessageBytes - 1);
  std::vector<OutcomeRecord> all(world_rank == 0 ? static_cast<std::size_t>(world_size) : 0);
  MPI_Gather(&r, static_cast<int>(sizeof r), MPI_BYTE, all.data(), static_cast<int>(sizeof r), MPI_BYTE, 0,
             MPI_COMM_WORLD);
  std::vector<Outcome> out;
  for (const auto& a : all) out.push_back({a.code, a.particle, std::string(a.message), a.seconds});
  return out;
}
#else
// A world of one: rank 0 is every rank, nothing is sent.
void send_command(Command, double) {}
Command receive_command(double&) { return Command::stop; }
void broadcast(double*, long) {}
void gather(const double* send, long count, double* recv, const std::vector<long>&, const std::vector<long>& offsets) {
  if (send != recv + offsets[0]) std::copy(send, send + count, recv + offsets[0]);
}
std::vector<Outcome> gather_outcomes(const Outcome& mine) { return {mine}; }
#endif

}  // namespace molsph::mpi
