#pragma once
// The command lines that run one ensemble member, shared by the runner (`ensemble run`) and the
// Snakemake workflow (`ensemble plan`), so that both simulate every member with the same
// arguments and write the same files.
#include <string>
#include <vector>

namespace silosense::ensemble {

// `simulate SCENARIO -o RUN --threads 1 --checkpoint-every S`: one thread, so that a member's
// result does not depend on how many run at once.
std::vector<std::string> simulate_args(const std::string& scenario, const std::string& run,
                                       double checkpoint_every_s);
// `simulate --resume RUN.ckpt -o RUN --threads 1 --checkpoint-every S`.
std::vector<std::string> resume_args(const std::string& checkpoint, const std::string& run,
                                     double checkpoint_every_s);
// `volume RUN -o SURFACE`.
std::vector<std::string> volume_args(const std::string& run, const std::string& surface);
// The checkpoint simulate keeps beside its run file.
std::string checkpoint_of(const std::string& run);
// The last line of a member's log that starts with "error:" or "failure:"; empty when none.
std::string last_error_in_log(const std::string& log);

}  // namespace silosense::ensemble
