// The task list and the cluster side without a cluster: task selection (--task, --task-range,
// the array index from the environment with a chunk), the listing's stable order, plan.json,
// collect's bytes against a local run's, the sbatch script and what formsim reads from Slurm's
// tools. The real Slurm is tests/batch/slurm_test.sh. Linked against formsim_batch alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "batch/plan.h"
#include "batch/plan_file.h"
#include "batch/runner.h"
#include "batch/slurm_backend.h"
#include "batch/spec.h"
#include "batch/tasks.h"
#include "core/diagnostics.h"
#include "script_worker.h"
#include "support/scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace formsim;
using namespace formsim::batch;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

using formsim::testing::scratch;

Plan two_by_two() {
  Plan p;
  p.name = "t";
  p.file = "specs/t.yaml";
  p.worlds = {"worlds/a.yaml", "worlds/b.yaml"};
  p.seeds = {1, 2};
  p.sets = {"duration.max_sim_s=5"};
  Factor f;
  f.key = "camera.effects.read_noise_dn";
  f.levels = {"0", "10"};
  p.factors = {f};
  return p;
}

TEST(Tasks, ListingIsThePlanOrder) {
  const Plan p = two_by_two();
  const auto jobs = jobs_of(p, "");
  ASSERT_EQ(jobs.size(), 8u);
  EXPECT_EQ(task_line(0, jobs[0]),
            "0\ta\tduration.max_sim_s=5 camera.effects.read_noise_dn=0\t1\t"
            "runs/a/camera.effects.read_noise_dn=0/seed-1");
  EXPECT_EQ(task_line(3, jobs[3]),
            "3\ta\tduration.max_sim_s=5 camera.effects.read_noise_dn=10\t2\t"
            "runs/a/camera.effects.read_noise_dn=10/seed-2");
  EXPECT_EQ(task_line(4, jobs[4]).substr(0, 4), "4\tb\t");
  // The same every time (a task index names one run everywhere).
  const auto again = jobs_of(p, "");
  for (std::size_t k = 0; k < jobs.size(); ++k)
    EXPECT_EQ(task_line(k, jobs[k]), task_line(k, again[k]));
  // A battery: no overrides is "-"; overrides that need quoting are quoted for sh.
  Plan b = battery_plan({"w/x.yaml"}, 1, {});
  EXPECT_EQ(task_line(0, jobs_of(b, "")[0]), "0\tx\t-\t1\truns/x/seed-1");
  b.sets = {"camera.tint=[1, 0, 0]", "name=it's"};
  EXPECT_EQ(task_line(0, jobs_of(b, "")[0]),
            "0\tx\t'camera.tint=[1, 0, 0]' 'name=it'\\''s'\t1\truns/x/seed-1");
}

TEST(Tasks, RangeParsing) {
  EXPECT_EQ(parse_task_range("3", 8, "--task"), (TaskRange{3, 3}));
  EXPECT_EQ(parse_task_range("2-5", 8, "--task-range"), (TaskRange{2, 5}));
  EXPECT_EQ(parse_task_range("0-7", 8, "--task-range").size(), 8u);
  for (const char* bad : {"", "-", "a", "3-", "-3", "1-2-3", "8", "5-9", "4-2", " 1", "1.5"})
    EXPECT_THROW(parse_task_range(bad, 8, "--task-range"), ArgError) << bad;
  try {
    parse_task_range("9", 8, "--task");
  } catch (const ArgError& e) {
    EXPECT_STREQ(e.what(), "--task '9': the plan's tasks are 0-7");
  }
}

TEST(Tasks, IndexFromTheEnvironmentWithAChunk) {
  std::map<std::string, std::string> env;
  const EnvLookup look = [&](const char* v) -> const char* {
    const auto it = env.find(v);
    return it == env.end() ? nullptr : it->second.c_str();
  };
  EXPECT_THROW(task_range_from_env(look, "", 1, 10), ArgError);  // none set
  env["AWS_BATCH_JOB_ARRAY_INDEX"] = "2";
  std::string used;
  EXPECT_EQ(task_range_from_env(look, "", 1, 10, &used), (TaskRange{2, 2}));
  EXPECT_EQ(used, "AWS_BATCH_JOB_ARRAY_INDEX");
  env["JOB_COMPLETION_INDEX"] = "1";  // Kubernetes before AWS
  EXPECT_EQ(task_range_from_env(look, "", 4, 10, &used), (TaskRange{4, 7}));
  EXPECT_EQ(used, "JOB_COMPLETION_INDEX");
  env["SLURM_ARRAY_TASK_ID"] = "2";  // Slurm first; the last chunk is short
  EXPECT_EQ(task_range_from_env(look, "", 4, 10, &used), (TaskRange{8, 9}));
  EXPECT_EQ(used, "SLURM_ARRAY_TASK_ID");
  EXPECT_THROW(task_range_from_env(look, "", 5, 10), ArgError);  // starts at 10: past the end
  EXPECT_EQ(task_range_from_env(look, "JOB_COMPLETION_INDEX", 1, 10), (TaskRange{1, 1}));
  EXPECT_THROW(task_range_from_env(look, "MY_INDEX", 1, 10), ArgError);  // not set
  env["MY_INDEX"] = "x1";
  EXPECT_THROW(task_range_from_env(look, "MY_INDEX", 1, 10), ArgError);
  EXPECT_THROW(task_range_from_env(look, "", 0, 10), ArgError);
  // Every chunk of every size covers the plan exactly once.
  for (std::size_t chunk : {1u, 3u, 4u, 10u, 11u}) {
    std::size_t next = 0;
    for (std::size_t i = 0; i * chunk < 10; ++i) {
      const TaskRange r = chunk_range(i, chunk, 10);
      EXPECT_EQ(r.first, next);
      next = r.last + 1;
    }
    EXPECT_EQ(next, 10u) << chunk;
  }
}

TEST(Tasks, ArraySpecsOfTheMissingChunks) {
  EXPECT_EQ(array_spec({0, 1, 2, 3, 4, 5, 6, 7}, 0), "0-7");
  EXPECT_EQ(array_spec({0, 1, 2, 3, 4, 5, 6, 7}, 4), "0-7%4");
  EXPECT_EQ(array_spec({3, 7, 9, 10, 11}, 2), "3,7,9-11%2");
  EXPECT_THROW(array_spec({}, 0), ArgError);
  EXPECT_EQ(chunks_of({0, 1, 2, 5, 9}, 1), (std::vector<std::size_t>{0, 1, 2, 5, 9}));
  EXPECT_EQ(chunks_of({0, 1, 2, 5, 9}, 4), (std::vector<std::size_t>{0, 1, 2}));
}

TEST(Tasks, ShellQuoting) {
  EXPECT_EQ(shell_quote("a.b=1"), "a.b=1");
  EXPECT_EQ(shell_quote("/x/y-z_1"), "/x/y-z_1");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("$(rm -rf /)"), "'$(rm -rf /)'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
}

TEST(PlanFile, RoundTrips) {
  PlanFile p;
  p.plan = two_by_two();
  p.cwd = "/home/me";
  const PlanFile back = parse_plan_json(plan_json(p));
  EXPECT_EQ(plan_json(back), plan_json(p));
  EXPECT_EQ(back.plan.worlds, p.plan.worlds);
  EXPECT_EQ(back.plan.factors.at(0).levels, p.plan.factors[0].levels);
  // Relative worlds are taken from the cwd for the workers; the run directories stay.
  const auto jobs = absolute_jobs(back, "/out");
  EXPECT_EQ(jobs[0].file, fs::path("/home/me/worlds/a.yaml"));
  EXPECT_EQ(jobs[0].dir, jobs_of(p.plan, "/out")[0].dir);
  EXPECT_THROW(parse_plan_json("{}"), Error);
  EXPECT_THROW(parse_plan_json("{\"formsim_plan\": 2}"), Error);
}

const char* kFakeWorker = R"(#!/bin/sh
out=$4; seed=$6
case "$*" in
  *mode=bad*) echo "bad things" >&2; exit 3 ;;
esac
printf '{"world":"w","seed":%s,"perception":"vision","sim_seconds":10,"wall_seconds":2,"ft2_m":[1.5],"pct_in_formation_after_ft2":90,"success":true,"failure_reason":"","detection":{"precision":1,"recall":0.75}}\n' "$seed" > "$out/summary.json"
)";

// collect rebuilds the reports from runs/ alone: the bytes that the sweep wrote, also after
// tasks were run one by one with --task.
TEST(Collect, WritesTheSameBytesAsTheRun) {
  const fs::path d = scratch("collect");
  std::ofstream(d / "w.yaml") << "name: w\n";
  const fs::path exe = d / "fake-formsim";
  std::ofstream(exe) << kFakeWorker;
  fs::permissions(exe, fs::perms::owner_all);
  std::ofstream(d / "spec.yaml") << "name: fake\nworlds: [w.yaml]\nseeds: 3\n"
                                    "factors:\n  fake.mode: [good, bad]\n";
  Diagnostics diags;
  auto spec = load_sweep_spec(d / "spec.yaml", diags);
  ASSERT_TRUE(spec) << diags.format_all();
  RunOptions o;
  o.jobs = 2;
  o.out = d / "out";
  o.command = script_worker(exe);
  o.quiet = true;
  ASSERT_EQ(run_plan(*spec, o), 0);
  std::map<std::string, std::string> wrote;
  for (const char* f : {"runs.csv", "report.json", "report.md"}) {
    wrote[f] = slurp(o.out / f);
    fs::remove(o.out / f);
  }
  const Collected c = collect(o.out, /*quiet=*/true);
  EXPECT_EQ(c.totals.done, 6);
  EXPECT_EQ(c.totals.failed, 3);
  for (const auto& [f, text] : wrote) EXPECT_EQ(slurp(o.out / f), text) << f;

  // The same runs made task by task (any order, any chunking) and collected: the same runs.csv.
  RunOptions t = o;
  t.out = d / "by-task";
  for (std::size_t k : {5u, 0u, 3u}) {
    t.tasks = TaskRange{k, k};
    ASSERT_EQ(run_plan(*spec, t), 0);
  }
  EXPECT_FALSE(fs::exists(t.out / "runs.csv"));  // task runs write no reports
  const Collected partial = collect(t.out, true);
  EXPECT_EQ(partial.totals.done, 3);
  t.tasks = TaskRange{0, 5};  // the rest; 0, 3 and 5 are done
  ASSERT_EQ(run_plan(*spec, t), 0);
  collect(t.out, true);
  EXPECT_EQ(slurp(t.out / "runs.csv"), wrote["runs.csv"]);
  EXPECT_THROW(collect(d / "nothing-here", true), Error);
}

TEST(Slurm, ScriptRendering) {
  SbatchScript s;
  s.tool = "sweep";
  s.name = "formsim-noise";
  s.out = "/cluster/out dir";
  s.tasks = 10;
  s.array = {0, 1, 2, 4};
  s.options.formsim_bin = "/opt/formsim/bin/formsim";
  s.options.chunk = 2;
  s.options.max_running = 3;
  s.options.partition = "gpu";
  s.options.time_limit = "0:30:00";
  s.options.mem = "2G";
  s.options.account = "lab";
  s.options.cpus_per_task = 2;
  s.options.extra_args = {"--gres=gpu:1"};
  const std::string t = sbatch_script(s);
  EXPECT_EQ(t.rfind("#!/bin/bash\n", 0), 0u);
  for (const char* line :
       {"\n#SBATCH --job-name=formsim-noise\n", "\n#SBATCH --array=0-2,4%3\n",
        "\n#SBATCH --output=\"/cluster/out dir/slurm-logs/%A_%a.out\"\n",
        "\n#SBATCH --cpus-per-task=2\n", "\n#SBATCH --partition=gpu\n",
        "\n#SBATCH --time=0:30:00\n", "\n#SBATCH --mem=2G\n", "\n#SBATCH --account=lab\n",
        "\n#SBATCH --gres=gpu:1\n",
        "\nexport LP_NUM_THREADS=\"${LP_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-1}}\"\n",
        "\nexec /opt/formsim/bin/formsim run-task '/cluster/out dir' --chunk 2 --task-from-env "
        "SLURM_ARRAY_TASK_ID\n",
        "#   sbatch '/cluster/out dir/formsim.sbatch'\n"})
    EXPECT_NE(t.find(line), std::string::npos) << line << "\n" << t;
  s.options.process_per_run = true;  // passed on to the tasks
  EXPECT_NE(sbatch_script(s).find(" --task-from-env SLURM_ARRAY_TASK_ID --process-per-run\n"),
            std::string::npos);
  // What sbatch's --output would misread, and line breaks, are refused.
  s.out = "/cluster/100%";
  EXPECT_THROW(sbatch_script(s), ArgError);
  s.out = "/cluster/out";
  s.options.extra_args = {"--x\n#SBATCH --y"};
  EXPECT_THROW(sbatch_script(s), ArgError);
}

TEST(Slurm, ReadsWhatSlurmSays) {
  EXPECT_EQ(parse_job_id("123\n"), "123");
  EXPECT_EQ(parse_job_id("123;cluster\n"), "123");
  EXPECT_EQ(parse_job_id("sbatch: error: nope\n"), "");
  const std::string show =
      "JobId=12 ArrayJobId=10 ArrayTaskId=2 JobName=x JobState=CANCELLED Reason=None\n"
      "JobId=11 ArrayJobId=10 ArrayTaskId=1 JobName=x JobState=TIMEOUT Reason=TimeLimit\n"
      "JobId=10 ArrayJobId=10 ArrayTaskId=0 JobName=x JobState=COMPLETED Reason=None\n"
      "JobId=13 ArrayJobId=10 ArrayTaskId=3-7%2 JobName=x JobState=PENDING Reason=JobArray\n";
  const auto st = parse_array_states(show);
  EXPECT_EQ(st.size(), 3u);
  EXPECT_EQ(st.at(0), "COMPLETED");
  EXPECT_EQ(st.at(1), "TIMEOUT");
  EXPECT_EQ(st.at(2), "CANCELLED");
}

}  // namespace
