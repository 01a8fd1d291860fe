// A downstream program on deltaarray::mpi: squares spread over the ranks, gathered in order.
#include <deltaarray/mpi/mpi.hpp>

#include <cstdio>

int main() {
  deltaarray::mpi::Environment mpi;
  const auto squares = deltaarray::mpi::distributedFor<double>(
      MPI_COMM_WORLD, "consumer_mpi", 5, 0, {}, [](long k, unsigned) { return double(k * k); });
  if (mpi.rank() == 0)
    std::printf("consumer_mpi: %zu squares, last %g\n", squares.size(), squares.back());
  return squares.size() == 5 && squares.back() == 16.0 ? 0 : 1;
}
