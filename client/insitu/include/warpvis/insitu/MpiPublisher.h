#pragma once
// The publisher of one rank of an MPI simulation: the rank and the number of ranks come from
// the communicator, so every rank of `mpirun -np N` publishes its own blocks of one live
// dataset and the daemon assembles them (Publisher.h, PublisherOptions::rank). Header only:
// warpvis_insitu itself does not link MPI; a simulation that includes this header does.

#include <warpvis/insitu/Publisher.h>

#include <mpi.h>

namespace warpvis::insitu {

inline Result<std::unique_ptr<Publisher>> createMpiPublisher(PublisherOptions options, MPI_Comm comm) {
  int rank = 0, ranks = 1;
  if (MPI_Comm_rank(comm, &rank) != MPI_SUCCESS || MPI_Comm_size(comm, &ranks) != MPI_SUCCESS) {
    return makeError(ErrorCode::Unavailable, "insitu: MPI_Comm_rank/MPI_Comm_size failed on the communicator");
  }
  options.rank = rank;
  options.ranks = ranks;
  return Publisher::create(std::move(options));
}

}  // namespace warpvis::insitu
