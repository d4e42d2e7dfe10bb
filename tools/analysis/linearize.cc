#include "tools/analysis/linearize.h"

#include <cmath>
#include <sstream>

#include "engine/evaluator.h"
#include "engine/value.h"
#include "tools/analysis/linear_systems.h"

namespace wiresim::analysis {

namespace {

std::vector<std::string> PortNames(const CompiledDiagram& cd, const std::vector<int>& blocks,
                                   bool inputs) {
  std::vector<std::string> names;
  for (int b : blocks) {
    const Block& block = *cd.flat.blocks[b].block;
    int width = inputs ? block.outputs()[0].width : block.inputs()[0].width;
    for (int k = 0; k < width; ++k) {
      std::string name = cd.flat.blocks[b].name;
      if (width > 1) name.append("[").append(std::to_string(k + 1)).append("]");
      names.push_back(std::move(name));
    }
  }
  return names;
}

// Evaluates x' and y at (x, u) with modes frozen.
class OperatingPoint {
 public:
  explicit OperatingPoint(CompiledDiagram& cd) : cd_(cd), ev_(cd) {
    x0_.assign(std::max(cd.num_states, 1), 0.0);
    ev_.Start(cd.settings().start_time, x0_);
    ev_.run().x = x0_.data();
    ev_.CalcOutputsMajor();  // modes at the operating point, then frozen
    for (int b : cd.root_inports) nu_ += ev_.diagram().info[b].input_widths[0];
    for (int b : cd.root_outports) ny_ += ev_.diagram().info[b].input_widths[0];
  }
  int nx() const { return cd_.num_states; }
  int nu() const { return nu_; }
  int ny() const { return ny_; }
  Eigen::VectorXd x0() const {
    return Eigen::Map<const Eigen::VectorXd>(x0_.data(), cd_.num_states);
  }

  void Evaluate(const Eigen::VectorXd& x, const Eigen::VectorXd& u, Eigen::VectorXd* xdot,
                Eigen::VectorXd* y) {
    int k = 0;
    for (int b : cd_.root_inports)
      for (double& v : ev_.input_default(b, 0)) v = u(k++);
    std::vector<double> xs(std::max(nx(), 1), 0.0), dx(std::max(nx(), 1), 0.0);
    for (int i = 0; i < nx(); ++i) xs[i] = x(i);
    ev_.run().time = cd_.settings().start_time;
    ev_.run().x = xs.data();
    ev_.CalcOutputs();
    ev_.CalcDerivatives(dx.data());
    xdot->resize(nx());
    for (int i = 0; i < nx(); ++i) (*xdot)(i) = dx[i];
    y->resize(ny());
    k = 0;
    for (int b : cd_.root_outports)
      for (double v : ev_.input(b, 0)) (*y)(k++) = v;
    ev_.run().x = x0_.data();
  }

 private:
  CompiledDiagram& cd_;
  Evaluator ev_;
  std::vector<double> x0_;
  int nu_ = 0, ny_ = 0;
};

void AppendMatrix(std::ostringstream& out, const char* name, const Eigen::MatrixXd& m) {
  out << name << ":";
  if (m.rows() == 0) {
    out << " []\n";
    return;
  }
  out << "\n";
  for (int r = 0; r < m.rows(); ++r) {
    out << "  - [";
    for (int c = 0; c < m.cols(); ++c) out << (c ? ", " : "") << FormatDouble(m(r, c));
    out << "]\n";
  }
}

void AppendNames(std::ostringstream& out, const char* name, const std::vector<std::string>& v) {
  out << name << ": [";
  // "u[2]" must be quoted inside a YAML flow sequence.
  for (size_t i = 0; i < v.size(); ++i) {
    bool plain = v[i].find_first_of("[]{},:#") == std::string::npos;
    out << (i ? ", " : "") << (plain ? v[i] : "\"" + v[i] + "\"");
  }
  out << "]\n";
}

void AppendVector(std::ostringstream& out, const Eigen::VectorXd& v) {
  out << "[";
  for (int i = 0; i < v.size(); ++i) out << (i ? ", " : "") << FormatDouble(v(i));
  out << "]";
}

// A, B, C and D are dense, and each of the n + m columns costs two evaluations of the whole
// diagram: bound their sizes before anything is allocated (20,000 states asked for 3.2 GB).
void CheckLinearizationSize(const CompiledDiagram& cd, int n, int m, int p) {
  auto refuse = [&](const std::string& what, int count) {
    throw DiagramError(cd.settings().loc,
                       "cannot linearize: " + std::to_string(count) + " " + what +
                           " are too many (at most " + std::to_string(kMaxLinearizeSize) +
                           "; A alone would take " +
                           std::to_string(static_cast<long>(n) * n * 8 / (1 << 20)) + " MB)");
  };
  if (n > kMaxLinearizeSize) refuse("states", n);
  if (m > kMaxLinearizeSize) refuse("inputs (top-level Inport elements)", m);
  if (p > kMaxLinearizeSize) refuse("outputs (top-level Outport elements)", p);
}

// A NaN or an infinity in a matrix is an operating point where the diagram is not
// differentiable (a division by zero, sqrt of a negative number at x = initial, u = 0): say so
// and name the state or input whose perturbation gave it, rather than print "nan".
void CheckFinite(const CompiledDiagram& cd, const Linearization& lin) {
  const std::pair<const char*, const Eigen::MatrixXd*> mats[] = {
      {"A", &lin.A}, {"B", &lin.B}, {"C", &lin.C}, {"D", &lin.D}};
  for (const auto& [name, mat] : mats) {
    for (int c = 0; c < mat->cols(); ++c) {
      for (int r = 0; r < mat->rows(); ++r) {
        if (std::isfinite((*mat)(r, c))) continue;
        const bool by_state = name[0] == 'A' || name[0] == 'C';
        const std::string& column = by_state ? lin.states[c] : lin.inputs[c];
        throw DiagramError(cd.settings().loc,
                           std::string("cannot linearize: ") + name + "(" + std::to_string(r + 1) +
                               ", " + std::to_string(c + 1) +
                               ") is not finite: the diagram is not differentiable in " +
                               (by_state ? "state '" : "input '") + column +
                               "' at the operating point (the initial state, inputs 0)");
      }
    }
  }
}

}  // namespace

Linearization LinearizeDiagram(CompiledDiagram& cd) {
  if (!cd.rates.empty())
    throw DiagramError(cd.settings().loc,
                       "linearize handles continuous diagrams only; this one "
                       "has discrete blocks (sample times)");
  Linearization lin;
  lin.states = cd.StateNames();
  lin.inputs = PortNames(cd, cd.root_inports, true);
  lin.outputs = PortNames(cd, cd.root_outports, false);
  CheckLinearizationSize(cd, cd.num_states, static_cast<int>(lin.inputs.size()),
                         static_cast<int>(lin.outputs.size()));
  OperatingPoint op(cd);
  const int n = op.nx(), m = op.nu(), p = op.ny();
  const Eigen::VectorXd x0 = op.x0();
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(m);
  lin.A.resize(n, n);
  lin.B.resize(n, m);
  lin.C.resize(p, n);
  lin.D.resize(p, m);
  Eigen::VectorXd fp, fm, yp, ym;
  // Central differences: error O(h^2) with h ~ 1e-5 relative, about 1e-10 relative overall.
  for (int j = 0; j < n; ++j) {
    double h = 1e-5 * std::max(1.0, std::abs(x0(j)));
    Eigen::VectorXd xp = x0, xm = x0;
    xp(j) += h;
    xm(j) -= h;
    op.Evaluate(xp, u0, &fp, &yp);
    op.Evaluate(xm, u0, &fm, &ym);
    lin.A.col(j) = (fp - fm) / (2 * h);
    lin.C.col(j) = (yp - ym) / (2 * h);
  }
  for (int j = 0; j < m; ++j) {
    double h = 1e-5;
    Eigen::VectorXd up = u0, um = u0;
    up(j) += h;
    um(j) -= h;
    op.Evaluate(x0, up, &fp, &yp);
    op.Evaluate(x0, um, &fm, &ym);
    lin.B.col(j) = (fp - fm) / (2 * h);
    lin.D.col(j) = (yp - ym) / (2 * h);
  }
  // Finite-difference noise (about 1e-10 relative) in entries that are exactly zero.
  CheckFinite(cd, lin);
  for (Eigen::MatrixXd* mat : {&lin.A, &lin.B, &lin.C, &lin.D}) {
    double scale = mat->size() ? mat->cwiseAbs().maxCoeff() : 0;
    *mat = mat->unaryExpr([scale](double v) { return std::abs(v) <= 1e-9 * scale ? 0.0 : v; });
  }
  return lin;
}

std::string LinearizationYaml(const Linearization& lin, bool with_tf) {
  std::ostringstream out;
  AppendNames(out, "states", lin.states);
  AppendNames(out, "inputs", lin.inputs);
  AppendNames(out, "outputs", lin.outputs);
  AppendMatrix(out, "A", lin.A);
  AppendMatrix(out, "B", lin.B);
  AppendMatrix(out, "C", lin.C);
  AppendMatrix(out, "D", lin.D);
  out << "poles: [";
  if (lin.A.rows() > 0) {
    Eigen::VectorXcd poles = Poles(lin.A);
    for (int i = 0; i < poles.size(); ++i) {
      std::string z = FormatComplex(poles(i), 10);
      bool complex = z.find('i') != std::string::npos;
      out << (i ? ", " : "") << (complex ? "\"" + z + "\"" : z);
    }
  }
  out << "]\n";
  if (with_tf) {
    // Each pair's polynomials come from characteristic polynomials of n x n matrices: O(n^3)
    // per pair, and coefficients that mean nothing past a few dozen states.
    const long pairs = static_cast<long>(lin.inputs.size()) * lin.outputs.size();
    if (lin.A.rows() > kMaxTransferFunctionStates || pairs > kMaxTransferFunctionPairs)
      throw DiagramError({}, "linearize --tf: " + std::to_string(lin.A.rows()) + " states and " +
                                 std::to_string(pairs) +
                                 " input-output pairs; --tf takes at most " +
                                 std::to_string(kMaxTransferFunctionStates) + " states and " +
                                 std::to_string(kMaxTransferFunctionPairs) +
                                 " pairs (the state-space matrices have no such limit)");
    out << "tf:\n";
    for (int o = 0; o < lin.C.rows(); ++o) {
      for (int i = 0; i < lin.B.cols(); ++i) {
        TransferFunction tf = SsToTf(lin.A, lin.B, lin.C, lin.D, o, i);
        // Coefficients at the level of the differences' noise are zeros of the true function.
        double scale = tf.num.size() ? tf.num.cwiseAbs().maxCoeff() : 0;
        tf.num =
            tf.num.unaryExpr([scale](double v) { return std::abs(v) <= 1e-8 * scale ? 0.0 : v; });
        out << "  - {output: \"" << lin.outputs[o] << "\", input: \"" << lin.inputs[i]
            << "\", num: ";
        AppendVector(out, tf.num);
        out << ", den: ";
        AppendVector(out, tf.den);
        out << "}\n";
      }
    }
  }
  return out.str();
}

}  // namespace wiresim::analysis
