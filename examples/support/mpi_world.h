// The MPI world of the campaign program, or a world of one when it was not started by an MPI
// launcher (or was built without MPI).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#ifdef HELIGUARD_HAVE_MPI
#include <mpi.h>
#endif

namespace heliguard::examples {

// The MPI world, or a world of one when the program was not started by an MPI launcher.
class World {
 public:
  World(int& argc, char**& argv) {
#ifdef HELIGUARD_HAVE_MPI
    if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK")) {
      int provided = 0;
      MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
      mpi_ = true;
    }
#else
    (void)argc;
    (void)argv;
    if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK")) {
      // Every process would be a whole campaign of its own, writing the same files.
      std::fprintf(stderr, "campaign: started by an MPI launcher, but built without MPI (install libopenmpi-dev and rebuild)\n");
      std::exit(2);
    }
#endif
  }
  ~World() {
#ifdef HELIGUARD_HAVE_MPI
    if (mpi_) MPI_Finalize();
#endif
  }
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool mpi() const { return mpi_; }

  // A stop from one rank stops all (an error on rank 0 must not leave the others waiting).
  [[noreturn]] void Abort(int code) const {
#ifdef HELIGUARD_HAVE_MPI
    if (mpi_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
  }

  void Barrier() const {
#ifdef HELIGUARD_HAVE_MPI
    if (mpi_) MPI_Barrier(MPI_COMM_WORLD);
#endif
  }

  // Rank 0's list of encounters to fly, to every rank.
  void Broadcast(std::vector<long>& todo) const {
#ifdef HELIGUARD_HAVE_MPI
    if (!mpi_ || size_ == 1) return;
    long n = static_cast<long>(todo.size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    todo.resize(static_cast<std::size_t>(n));
    MPI_Bcast(todo.data(), static_cast<int>(n), MPI_LONG, 0, MPI_COMM_WORLD);
#else
    (void)todo;
#endif
  }

  // Rows travel to rank 0 as text (tag 1); an empty message (tag 2) says a rank is done.
  void Send(const std::string& row) const {
#ifdef HELIGUARD_HAVE_MPI
    MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, row.empty() ? 2 : 1, MPI_COMM_WORLD);
#else
    (void)row;
#endif
  }
  // A row from another rank if one is waiting ("" and done_ranks += 1 for a done message).
  bool Receive(std::string& row, int& done_ranks) const {
#ifdef HELIGUARD_HAVE_MPI
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return false;
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    row.assign(static_cast<std::size_t>(count), '\0');
    MPI_Recv(row.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (status.MPI_TAG == 2) ++done_ranks;
    return true;
#else
    (void)row;
    (void)done_ranks;
    return false;
#endif
  }

 private:
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
};

}  // namespace heliguard::examples
