// The pool's conversation with a persistent worker (batch/worker_protocol.h).
#include "batch/worker_protocol.h"

#include <gtest/gtest.h>

#include <string>

#include "formsim/error.h"

namespace {

using namespace formsim::batch;

TEST(WorkerProtocol, ARequestRoundTripsWhateverItsArgumentsHold) {
  const WorkerRequest r{"/runs/a b/worker.log",
                        {"run", "w.yaml", "--set", "name=two\nlines", "back\\slash\\n", "", "end"}};
  const std::string bytes = encode_request(r);
  EXPECT_EQ(bytes.substr(0, 26), "log /runs/a b/worker.log\na");
  EXPECT_NE(bytes.find("arg name=two\\nlines\n"), std::string::npos) << bytes;
  EXPECT_NE(bytes.find("arg back\\\\slash\\\\n\n"), std::string::npos) << bytes;

  // Fed a byte at a time, with the next request behind it.
  RequestReader reader;
  const std::string two = bytes + encode_request({"x.log", {}});
  std::optional<WorkerRequest> got;
  std::size_t i = 0;
  for (; i < two.size() && !got; ++i) {
    reader.feed(&two[i], 1);
    got = reader.next();
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(i, bytes.size());  // complete exactly at its "end" line
  EXPECT_EQ(got->log, r.log);
  EXPECT_EQ(got->args, r.args);
  EXPECT_FALSE(reader.next());
  EXPECT_FALSE(reader.pending());
  reader.feed(two.data() + i, two.size() - i);
  const auto second = reader.next();
  ASSERT_TRUE(second);
  EXPECT_EQ(second->log, "x.log");
  EXPECT_TRUE(second->args.empty());
  EXPECT_FALSE(reader.pending());
}

TEST(WorkerProtocol, AGarbledRequestIsAnError) {
  for (const std::string bad : {"log x\nrun w.yaml\nend\n", "arg run\nend\n" /* no log */}) {
    RequestReader r;
    r.feed(bad.data(), bad.size());
    EXPECT_THROW(r.next(), formsim::Error) << bad;
  }
}

TEST(WorkerProtocol, TheAnswerIsTheExitStatusAndWhetherTheWorkerGoesOn) {
  std::string buffer = encode_reply({2, false}) + encode_reply({0, true}) + "do";
  EXPECT_EQ(buffer, "done 2\ndone 0 last\ndo");
  auto r = take_reply(buffer);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 2);
  EXPECT_FALSE(r->last);
  r = take_reply(buffer);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 0);
  EXPECT_TRUE(r->last);
  EXPECT_FALSE(take_reply(buffer));  // incomplete
  buffer += "ne 137\n";
  EXPECT_EQ(take_reply(buffer)->status, 137);
  EXPECT_TRUE(buffer.empty());
  for (const char* bad : {"done\n", "done x\n", "done 1 2\n", "ok 0\n", "done \n", "done last\n",
                          "done 0 last last\n"}) {
    std::string b = bad;
    EXPECT_THROW(take_reply(b), formsim::Error) << bad;
  }
}

}  // namespace
