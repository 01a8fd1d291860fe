// The learning module's results, printed bit for bit (hexadecimal floats): built twice, in the
// header-only mode and against deltaarray::compiled (core/compiled_lib.hpp), and the two
// outputs must be identical (tests/learning/CMakeLists.txt, compare_outputs.cmake). Exercises
// what the compiled mode moves into the library: the layers' passes and initialisation,
// Sequential, Adam, the standardiser, the model files, makeMlp, PointInverseModel, the
// Gaussian policy and REPS with the default solver.
#include <cstdio>
#include <sstream>

#include "deltaarray/learning/learning.hpp"

namespace {

void print(const char* what, const Eigen::MatrixXd& m) {
  std::printf("%s", what);
  for (Eigen::Index i = 0; i < m.size(); ++i)
    std::printf(" %a", m.data()[i]);
  std::printf("\n");
}

}  // namespace

int main() {
  using namespace deltaarray;
  // A network with every layer kind, trained a few epochs, saved and loaded.
  nn::Sequential net = nn::makeInverseTransposeConv<4, 4>(3);
  Rng rng(5);
  Eigen::MatrixXd inputs(2, 16);
  for (Eigen::Index i = 0; i < inputs.size(); ++i)
    inputs.data()[i] = rng.uniform(-1.0, 1.0);
  const Eigen::MatrixXd targets = Eigen::MatrixXd::Constant(net.outputShape().size(), 16, 0.25);
  nn::Adam adam;
  nn::TrainOptions train;
  train.epochs = 5;
  train.batchSize = 4;
  const nn::TrainResult trained = nn::fit(net, adam, inputs, targets, train);
  std::printf("train %s %a\n", nn::toString(trained.status), trained.loss);
  print("parameters", net.parameters());
  std::stringstream file;
  nn::save(file, net);
  nn::Sequential loaded = nn::loadSequential(file);
  print("loaded", loaded.forward(inputs));

  // PointInverseModel: two MLPs and the distal teacher.
  nn::PointInverseOptions pointOptions;
  pointOptions.hidden = {6};
  pointOptions.train.epochs = 3;
  pointOptions.teacher.epochs = 3;
  nn::PointInverseModel point(2, pointOptions);
  const Eigen::MatrixXd contexts = inputs.leftCols(8);
  const Eigen::MatrixXd commands = inputs.rightCols(8);
  const Eigen::MatrixXd outcomes = 0.5 * (contexts + commands);
  const nn::PointInverseFit fitted = point.fit(contexts, commands, outcomes);
  std::printf("point %a %a %a\n", fitted.direct.loss, fitted.forward.loss, fitted.distal.loss);
  print("command", point.command(contexts.col(0), outcomes.col(1)));

  // REPS on a quadratic, the default (Newton) dual.
  const Eigen::Vector3d optimum(0.3, -0.2, 0.1);
  Reps reps(GaussianPolicy::isotropic(Eigen::VectorXd::Zero(3), 0.5), RepsOptions{}, 7);
  const RepsRunResult run =
      reps.run([&](const Eigen::VectorXd& x) { return -(x - optimum).squaredNorm(); }, 20);
  std::printf("reps %a\n", run.bestReturn);
  print("mean", reps.policy().mean());
  print("covariance", reps.policy().covariance());
  std::printf("logDensity %a\n", reps.policy().logDensity(optimum));
  return 0;
}
