#pragma once
// The command-line reader of the case benchmarks (bench_dem_es_window, bench_dem_settle_scaling):
//   bench::Args args(argc, argv);
//   while (args.next()) {
//     if (args.is("--case")) case_path = args.value();
//     else if (args.is("--trace")) trace = true;
//     else return args.unknown();
//   }
// value() of an option given last exits with status 2 naming it; unknown() prints the option and returns 2.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace ryudo::bench {

class Args {
 public:
  Args(int argc, char** argv) : argc_(argc), argv_(argv) {}
  bool next() {
    if (++a_ >= argc_) return false;
    opt_ = argv_[a_];
    return true;
  }
  bool is(const char* name) const { return opt_ == name; }
  std::string value() {
    if (a_ + 1 >= argc_) {
      std::fprintf(stderr, "%s needs a value\n", opt_.c_str());
      std::exit(2);
    }
    return argv_[++a_];
  }
  int unknown() const {
    std::fprintf(stderr, "unknown option %s\n", opt_.c_str());
    return 2;
  }

 private:
  int argc_;
  char** argv_;
  int a_ = 0;
  std::string opt_;
};

}  // namespace ryudo::bench
