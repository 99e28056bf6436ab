// Numbers on the command line that used to hang a loop, trip ODE's assertions, reach undefined
// float-to-integer conversions or be written into every figure: each is refused before any work
// starts, with the option, the bounds and the unit in the message.
#include <gtest/gtest.h>

#include <string>

#include "tests/tools/cli.hpp"

namespace capstep::test {
namespace {

struct BadInput {
  const char* args;
  const char* message;
  int exit_code;
};

constexpr int kCliValidation = 105;  // CLI11's ValidationError
constexpr int kUsage = 2;

TEST(BadNumbersCli, AreRefusedBeforeAnyWork) {
  const BadInput cases[] = {
      {"latency --period 1ns --duration 1s", "--period must be in [10us, 1s] (got '1ns')", kUsage},
      {"latency --period 1ms --duration 100h", "--duration must be at most 24h", kUsage},
      {"dxl hil-soak --seconds -1", "--seconds: '-1' is not a finite number in [0.1, 1e+06] s",
       kCliValidation},
      {"dxl hil-soak --seconds nan", "--seconds: 'nan' is not a finite number", kCliValidation},
      {"dxl hil-soak --rate 1e9", "--rate: '1e9' is not a finite number in [1, 4000] Hz",
       kCliValidation},
      {"dxl hil-soak --rate 0", "--rate: '0' is not a finite number", kCliValidation},
      {"dxl hil-soak --rate -250", "--rate: '-250' is not a finite number", kCliValidation},
      {"dxl hil-soak --drop 2", "--drop: '2' is not a finite number in [0, 1]", kCliValidation},
      {"dxl emulate --seconds -1", "--seconds: '-1' is not a finite number in [0, 1e+06] s",
       kCliValidation},
      {"dxl emulate --seconds nan", "--seconds: 'nan' is not a finite number", kCliValidation},
      {"push --recovery nan", "--recovery: 'nan' is not a finite number in [0.5, 60] s",
       kCliValidation},
      {"push --max-impulse nan", "--max-impulse: 'nan' is not a finite number in [0, 100] N s",
       kCliValidation},
      {"push --max-impulse 9x", "--max-impulse: '9x' is not a finite number", kCliValidation},
      {"push --seed -3", "--seed: Value -3 not in range", kCliValidation},
      {"sim stand --step 0", "--step: '0' is not a finite number in [1e-05, 0.01] s",
       kCliValidation},
      {"sim stand --step -0.001", "--step: '-0.001' is not a finite number", kCliValidation},
      {"sim stand --seed -1", "--seed: Value -1 not in range", kCliValidation},
      {"walk --duration nan", "--duration: 'nan' is not a finite number in [1, 36000] s",
       kCliValidation},
      {"identify --duration inf", "--duration: 'inf' is not a finite number in [1, 3600] s",
       kCliValidation},
      {"identify --step-sizes 0.15,nan", "--step-sizes: 'nan' is not a finite number",
       kCliValidation},
      {"run --duration nan", "--duration: 'nan' is not a finite number in [0, 1e+07] s",
       kCliValidation},
      {"run --rate nan", "--rate: 'nan' is not a finite number in [10, 4000] Hz", kCliValidation},
      {"run --stand nan", "--stand: 'nan' is not a finite number in [0, 60] s", kCliValidation},
      {"run --max-impulse nan", "--max-impulse: 'nan' is not a finite number in [0, 50] N s",
       kCliValidation},
      {"run --hw hil --drop-status 2", "--drop-status: '2' is not a finite number in [0, 1]",
       kCliValidation},
  };
  for (const BadInput& c : cases) {
    const CliResult r = run_capstep(c.args);
    EXPECT_EQ(r.status, c.exit_code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
}

}  // namespace
}  // namespace capstep::test
