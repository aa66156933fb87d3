// The one place molsph talks to MPI (src/core/mpi_world.cpp is the only file that includes
// <mpi.h>). A build without MPI (MOLSPH_MPI=OFF, or no MPI found) compiles the same calls as a
// world of one rank, so nothing above this header needs an #ifdef.
//
// A run under `mpirun -n N` (N > 1) is a distributed right-hand side (system/distributed_rhs.hpp):
// rank 0 runs the whole driver (integrator, outputs, checkpoints) as a serial run does; at each
// right-hand-side evaluation it broadcasts the state and every rank evaluates the particles it
// owns, which rank 0 gathers. These calls are that protocol's vocabulary.
#pragma once

#include <string>
#include <vector>

namespace molsph::mpi {

/// Initialises MPI when the process was started by an MPI launcher (mpirun / mpiexec set
/// OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE) and the build has MPI; otherwise a world of one.
/// A serial `molsph run` therefore never starts MPI. Finalises on destruction.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

/// The rank count an MPI launcher asked for (its environment), 1 when not launched by one.
[[nodiscard]] int launcher_size();
/// True when this build has MPI (CMake option MOLSPH_MPI).
[[nodiscard]] bool built_with_mpi();
[[nodiscard]] int rank();
[[nodiscard]] int size();
/// Ends every rank with `code` as the job's exit status (MPI_Abort); a world of one exits.
[[noreturn]] void abort(int code);

/// What rank 0 asks the other ranks to do next.
enum class Command : int { rhs = 1, stop = 2, amplification = 3, interaction = 4, rebalance = 5 };

/// Rank 0: announces the next command (with the time of an rhs evaluation).
void send_command(Command c, double t);
/// Ranks > 0: waits for rank 0's next command.
[[nodiscard]] Command receive_command(double& t);

/// Rank 0's `data[0, n)` to every rank.
void broadcast(double* data, long n);

/// Gathers onto rank 0: rank r's `count` values from `send` land at `recv + offsets[r]`
/// (counts[r] values). On rank 0, `send` may alias its own slot (it is then not copied).
void gather(const double* send, long count, double* recv, const std::vector<long>& counts,
            const std::vector<long>& offsets);

/// A rank's outcome of one evaluation: 0 ok, otherwise an error class and its message.
struct Outcome {
  // 0 ok, 1 unstable, 2 out of memory, 3 other error; 4 a non-finite state in the rank's own
  // rows, found before its evaluation (it takes precedence over every other failure, as the
  // serial right-hand side checks the whole state first)
  int code = 0;
  long particle = -1;
  std::string message;
  double seconds = 0.0;  // the rank's time for the evaluation (load balance)
};
/// Gathers every rank's outcome onto rank 0 (on other ranks the result is empty).
[[nodiscard]] std::vector<Outcome> gather_outcomes(const Outcome& mine);

}  // namespace molsph::mpi
