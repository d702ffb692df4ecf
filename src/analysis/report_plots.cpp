// The analysis plots (report.hpp's writePlots): data files and a gnuplot script in a staged
// directory, gnuplot run without a shell.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <signal.h>
#include <sstream>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "report_number.hpp"
#include "rwtacho/analysis/report.hpp"
#include "rwtacho/io/staged_dir.hpp"

namespace rwtacho::analysis {

namespace {

/// The forked child's part of runGnuplot: never returns. It dies with its parent: a run killed
/// while plotting (SIGKILL, or SIGINT/SIGTERM after the cleanup) leaves no gnuplot behind, writing
/// into the staging directory that the next run or the cleanup removes.
[[noreturn]] void execGnuplot(const std::string& dir, const std::string& script, int out[2], pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) {  // the parent died before the prctl
    ::_exit(125);
  }
  ::dup2(out[1], STDOUT_FILENO);
  ::dup2(out[1], STDERR_FILENO);
  ::close(out[0]);
  ::close(out[1]);
  if (::chdir(dir.c_str()) != 0) {
    ::_exit(126);
  }
  ::execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
  ::_exit(127);
}

/// Runs gnuplot on `script` (a file name) inside `dir`, without a shell: no character of either
/// is ever interpreted. gnuplot's output goes to stderr. Returns its exit status, or -1.
int runGnuplot(const std::string& dir, const std::string& script) {
  int out[2];
  if (::pipe(out) != 0) {
    return -1;
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(out[0]);
    ::close(out[1]);
    return -1;
  }
  if (pid == 0) {
    execGnuplot(dir, script, out, parent);
  }
  ::close(out[1]);
  char buf[256];
  std::string output;
  for (;;) {
    const ssize_t n = ::read(out[0], buf, sizeof buf);
    if (n > 0) {
      output.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(out[0]);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0) {
    if (errno != EINTR) {
      return -1;
    }
  }
  if (!output.empty()) {
    std::fprintf(stderr, "%s", output.c_str());
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/// A PNG ends with its IEND chunk (length 0, "IEND", CRC AE 42 60 82): a truncated one does not.
bool pngComplete(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return false;
  }
  unsigned char tail[12] = {};
  const bool ok = std::fseek(f, -12, SEEK_END) == 0 && std::fread(tail, 1, 12, f) == 12;
  std::fclose(f);
  static const unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  return ok && std::memcmp(tail, kIend, 12) == 0;
}

bool haveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

}  // namespace

std::string writePlots(const AnalysisResult& r, const std::string& dir, std::vector<std::string>& written) {
  written.clear();
  if (!haveGnuplot()) {
    return "plots need gnuplot, which is not installed (apt-get install gnuplot-nox)";
  }
  // Everything is written into a staging directory inside `dir` and moved in only when complete:
  // a kill or a full disk leaves the plots already there as they were (io/staged_dir.hpp).
  io::StagedDirectory staged(dir);
  if (!staged.error().empty()) {
    return staged.error();
  }
  auto open = [&](const std::string& name) { return io::StagedDirectory::File(staged, name); };
  int stepRows = 1;
  // data
  {
    auto f = open("counts.dat");
    const std::size_t n = std::min<std::size_t>(r.t.size(), 300);
    for (std::size_t i = 0; i < n; ++i) {
      f << r.t[i] << " " << r.counts[i] << " " << r.predictedInitial[i] << " " << r.predictedFinal[i] << "\n";
    }
  }
  // a bin without samples has no error to draw: NaN, which gnuplot leaves out (not a zero)
  auto binError = [](const std::vector<Bin>& bins, std::size_t i) {
    return i < bins.size() && bins[i].samples > 0 ? reportNumber(bins[i].meanError, 8) : std::string("NaN");
  };
  {
    auto f = open("error_time.dat");
    for (std::size_t i = 0; i < r.where.byTime.size(); ++i) {
      const Bin& a = r.where.byTime[i];
      f << 0.5 * (a.lo + a.hi) << " " << binError(r.where.byTime, i) << " " << binError(r.whereFinal.byTime, i) << "\n";
    }
  }
  {
    auto f = open("error_phase.dat");
    for (std::size_t i = 0; i < r.where.byPulse.size(); ++i) {
      f << i << " " << binError(r.where.byPulse, i) << " " << binError(r.whereFinal.byPulse, i) << "\n";
    }
  }
  {
    auto f = open("error_phirem.dat");
    for (std::size_t i = 0; i < r.where.byPhiRem.size(); ++i) {
      const Bin& a = r.where.byPhiRem[i];
      f << 0.5 * (a.lo + a.hi) << " " << binError(r.where.byPhiRem, i) << " " << binError(r.whereFinal.byPhiRem, i)
        << "\n";
    }
  }
  const bool haveFinal = !r.whereFinal.spectrumPower.empty();
  {
    // power over the background, the same normalisation the text's lines are judged by
    auto f = open("spectrum.dat");
    for (std::size_t i = 0; i < r.where.spectrumPower.size(); ++i) {
      f << r.where.spectrumCyclesPerRev[i] << " " << r.where.spectrumPower[i];
      if (haveFinal) {
        f << " "
          << (i < r.whereFinal.spectrumPower.size() ? reportNumber(r.whereFinal.spectrumPower[i], 8)
                                                    : std::string("NaN"));
      }
      f << "\n";
    }
  }
  {
    // the lines the text reports, labelled as in the text (before, and after when there is an after)
    auto f = open("spectrum_lines.dat");
    for (const SpectralLine& l : r.where.lines) {
      f << l.perRevolution << " " << l.aboveBackground << " \"" << reportNumber(l.perRevolution, 4)
        << (l.harmonic > 0 ? (l.aliased ? " (alias of " : " (") + std::to_string(l.harmonic) + "x rev)"
                           : std::string(""))
        << "\"\n";
    }
  }
  {
    auto f = open("steps.dat");
    f << "0 \"paper" << (r.model.empty() ? "" : "+user") << "\" " << r.initial.meanNll << " "
      << std::max(0.0, r.initial.noiseFloor) << "\n";
    int k = 1;
    stepRows = 1;
    for (const Step& s : r.steps) {
      if (!s.added.empty()) {
        f << k++ << " \"+" << s.added << "\" " << s.errorAfter << " " << std::max(0.0, s.noiseFloorAfter) << "\n";
        ++stepRows;
      }
    }
  }
  {
    auto f = open("speed.dat");
    const std::size_t n = r.t.size();
    const double w1 = r.speed.oneCountRpm;
    for (std::size_t i = 0; i < n; i += std::max<std::size_t>(1, n / 4000)) {
      const double wM = 60.0 * r.counts[i] / (r.pulsesPerRev * r.tsSec);
      f << r.t[i] << " " << wM - r.speedRpmFinal[i] << " " << w1 << " " << w1 + r.speed.misplacementRpm << "\n";
    }
  }
  if (!r.offsetsDeg.empty()) {
    auto f = open("offsets.dat");
    for (std::size_t k = 0; k < r.offsetsDeg.size(); ++k) {
      f << k << " " << r.offsetsDeg[k] << " " << std::max(0.0, r.offsetErrDeg[k]) << "\n";
    }
  }
  // script
  const std::string gp = dir + "/plots.gp";
  {
    auto g = open("plots.gp");
    g << "# gnuplot script written by rwtacho analyze; run: gnuplot plots.gp (in this directory)\n";
    g << "set terminal pngcairo size 1000,600 font 'sans,10'\nset grid\nset key outside right top\n";
    g << "set output 'counts.png'\nset title 'Counts: logged and predicted (first samples)'\n"
         "set xlabel 't (s)'\nset ylabel 'count'\n"
         "plot 'counts.dat' u 1:2 w p pt 7 ps 0.6 t 'logged', '' u 1:3 w steps lw 1 t 'model before', "
         "'' u 1:4 w steps lw 1 dt 2 t 'model after'\n";
    // errors are >= 0: the y axis starts at 0 (one populated bin, e.g. phi_rem at one speed, would
    // otherwise be an empty y range)
    g << "set yrange [0:*]\n";
    g << "set output 'error_time.png'\nset title 'Error by time'\nset xlabel 't (s)'\n"
         "set ylabel 'mean -log p per sample (nats)'\nset style fill solid 0.5\n"
         "plot 'error_time.dat' u 1:2 w lp t 'before', '' u 1:3 w lp t 'after'\n";
    g << "set output 'error_phase.png'\nset title 'Error by wheel phase (pulse index)'\nset xlabel 'pulse index'\n"
         "set boxwidth 0.4\nplot 'error_phase.dat' u ($1-0.2):2 w boxes t 'before', '' u ($1+0.2):3 w boxes t "
         "'after'\n";
    g << "set output 'error_phirem.png'\nset title 'Error by phi_{rem} (Fig. 8: anomalies near 0 and 360/P)'\n"
         "set xlabel 'phi_{rem} (deg)'\nset boxwidth 0.8 relative\n"
         "plot 'error_phirem.dat' u 1:2 w lp t 'before', '' u 1:3 w lp t 'after'\n";
    const double threshold = std::log(std::max(1.0, 0.5 * static_cast<double>(r.samples)) / 0.01);
    g << "set autoscale y\n";
    g << "set output 'spectrum.png'\nset title 'Spectrum of the count residual over its background (lines: as in the "
         "text)'\n"
         "set xlabel 'cycles per revolution'\nset ylabel 'power / background'\nset logscale y\n"
         "plot 'spectrum.dat' u 1:($2+1e-6) w l t 'before'"
      << (haveFinal ? ", '' u 1:($3+1e-6) w l t 'after'" : "") << ", " << threshold
      << " w l dt 2 lc rgb 'gray40' t 'line threshold (false alarm 0.01)'"
      << (r.where.lines.empty() ? std::string("")
                                : ", 'spectrum_lines.dat' u 1:2 w p pt 6 ps 1.5 lc rgb 'red' t 'lines in the text', "
                                  "'' u 1:2:3 w labels left offset 1,0.5 noenhanced t ''")
      << "\nunset logscale y\n";
    g << "set output 'error_steps.png'\nset title 'The analysis loop: error at each step'\nset xlabel ''\n"
         "set ylabel 'error (nats/sample)'\nset style fill solid 0.6\nset boxwidth 0.5\n"
         "set xrange [-0.5:"
      << stepRows - 0.5
      << "]\nset xtics noenhanced\n"
         "plot 'steps.dat' u 1:3:xtic(2) w boxes t 'error', '' u 1:4 w lp pt 7 t 'noise floor'\n"
         "set xtics enhanced\nset autoscale x\n";
    g << "set output 'speed_error.png'\nset title 'Speed from each count minus the model speed, with the paper "
         "bounds'\n"
         "set xlabel 't (s)'\nset ylabel 'rpm'\nunset xtics\nset xtics\n"
         "plot 'speed.dat' u 1:2 w p pt 7 ps 0.3 t 'w_M - w', '' u 1:3 w l t 'eq 12 +w_{M,1CNT}', '' u 1:(-$3) w l lc "
         "2 t '', "
         "'' u 1:4 w l dt 2 t 'eq 30 +(w_{M,1CNT}+w_e)', '' u 1:(-$4) w l dt 2 lc 3 t ''\n";
    if (!r.offsetsDeg.empty()) {
      g << "set output 'offsets.png'\nset title 'Fitted pulse offsets (nonuniformity)'\nset xlabel 'pulse index'\n"
           "set ylabel 'offset (deg)'\nplot 'offsets.dat' u 1:2:3 w yerrorbars pt 7 t 'd_k +- 1 s.e.'\n";
    }
  }
  if (!staged.error().empty()) {
    return staged.error();
  }
  if (runGnuplot(staged.staging(), "plots.gp") != 0) {
    return "gnuplot failed on " + gp + "; the files in " + dir + " are unchanged";
  }
  std::vector<std::string> pngs;
  for (const char* name : {"counts.png", "error_time.png", "error_phase.png", "error_phirem.png", "spectrum.png",
                           "error_steps.png", "speed_error.png", "offsets.png"}) {
    struct stat s {};
    if (::stat((staged.staging() + "/" + name).c_str(), &s) == 0) {
      // gnuplot reports no error when the disk fills up under it: check each PNG is whole
      if (!pngComplete(staged.staging() + "/" + name)) {
        return dir + "/" + name + ": gnuplot wrote an incomplete PNG (disk full?); the files in " + dir +
               " are unchanged";
      }
      staged.adopt(name);
      pngs.push_back(dir + "/" + name);
    }
  }
  const std::string err = staged.commit();
  if (!err.empty()) {
    return err;
  }
  written = pngs;
  return "";
}

}  // namespace rwtacho::analysis
