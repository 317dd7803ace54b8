// ChangeBook: the answers of the parameter-change protocol (idl/bolter.idl ParameterChange),
// driven as a service drives it. Each expectation follows from the protocol's rules written in
// change_book.hpp, not from the class's output.
#include <gtest/gtest.h>

#include "bolter/services/change_book.hpp"

using bolter::services::ChangeBook;

TEST(ChangeBook, JudgesEachRequestIdOnceHoweverOftenItIsResent) {
  ChangeBook b;
  EXPECT_TRUE(b.judge(7));
  EXPECT_FALSE(b.judge(7));  // the sender's re-sends until answered
  EXPECT_FALSE(b.judge(7));
  EXPECT_TRUE(b.judge(8));
  EXPECT_TRUE(b.judge(7));  // only the one judged last is a re-send: 7 after 8 is new
}

TEST(ChangeBook, JudgesUnnumberedRequestsEveryTime) {
  ChangeBook b;
  EXPECT_TRUE(b.judge(0));
  EXPECT_TRUE(b.judge(0));
}

TEST(ChangeBook, AnswersTheAdoptionOfAStagedRequestExactlyOnce) {
  ChangeBook b;
  EXPECT_EQ(b.adopted(0), 0u);  // the loop has taken nothing over
  EXPECT_EQ(b.stage(5, false), 0u);
  EXPECT_EQ(b.pending(), 5u);
  EXPECT_EQ(b.adopted(0), 0u);  // staged, not yet taken over: no answer
  EXPECT_EQ(b.adopted(5), 5u);  // CHANGE_ACCEPTED once ...
  EXPECT_EQ(b.pending(), 0u);
  EXPECT_EQ(b.adopted(5), 0u);  // ... and never again for the same adoption
}

TEST(ChangeBook, NamesTheStagedRequestASecondOneSupersedes) {
  ChangeBook b;
  b.stage(5, false);
  // The loop still held 5: it is refused as superseded by 6, and 6 is the one pending.
  EXPECT_EQ(b.stage(6, true), 5u);
  EXPECT_EQ(b.pending(), 6u);
  EXPECT_EQ(ChangeBook::superseded_reason(6), "superseded by change 6 before it took effect");
  EXPECT_EQ(b.adopted(6), 6u);
}

TEST(ChangeBook, DoesNotRefuseARequestTheLoopTookOverBeforeTheNextWasStaged) {
  ChangeBook b;
  b.stage(5, false);
  // The loop took 5 over before 6 arrived (it no longer held a staged one), and the service
  // has not answered that yet: 5 is not superseded, its adoption is still answered, then 6's.
  EXPECT_EQ(b.stage(6, false), 0u);
  EXPECT_EQ(b.pending(), 6u);
  EXPECT_EQ(b.adopted(5), 5u);
  EXPECT_EQ(b.pending(), 6u);  // 6 still waits for its tick
  EXPECT_EQ(b.adopted(6), 6u);
  EXPECT_EQ(b.pending(), 0u);
}
