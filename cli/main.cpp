/// dribble: design the elastic finger of a blind ball-dribbling robot.
#include <csignal>
#include <iostream>
#include <memory>

#include "cli/command_line.h"
#include "cli/exit_codes.h"
#include "cli/mpi_session.h"
#include "model/core/validation.h"

int main(int argc, char** argv) {
  using namespace dribble;
  // A file-size limit (ulimit -f) must fail a write with EFBIG, which the
  // atomic writers report while the old file stays intact, instead of
  // killing the process in the middle of it.
  std::signal(SIGXFSZ, SIG_IGN);
  // Under mpirun every rank runs main(); without a launcher this is a group
  // of one that never touches MPI.
  std::unique_ptr<MpiSession> session;
  try {
    session = std::make_unique<MpiSession>(&argc, &argv);
  } catch (const std::exception& e) {
    std::cerr << "dribble: " << e.what() << "\n";
    return kExitBadInput;
  }
  // Rank 0 speaks for the group; the others keep their stdout (and the
  // parser's messages) to themselves. A stream without a buffer drops output.
  std::ostream silent(nullptr);
  const CommandStreams streams{session->root() ? std::cout : silent,
                               session->root() ? std::cerr : silent, std::cerr};
  // An exception on one rank would leave the others waiting in a collective:
  // it ends them all (MPI_Abort; nothing happens in a group of one).
  auto fail = [&](int code) {
    session->Abort(code);
    return code;
  };
  try {
    return RunCommandLine(argc, argv, *session, streams);
  } catch (const InvalidParameters& e) {
    std::cerr << e.what();
    return fail(kExitBadInput);
  } catch (const std::exception& e) {
    std::cerr << "dribble: " << e.what() << "\n";
    return fail(kExitComputationFailed);
  }
}
