// The record of what happened during a run: DIR/events.csv (docs/format.md, events.csv).
//
// One row per event, `time,block,event,detail`, in the order the event loop met them:
//   zero_crossing  a located crossing; detail `rising N` or `falling N`, N the function's index
//                  within its block, from 1
//   mode           a block's mode changed at a major step (not at one of its own crossings)
//   reset          a block reset a state (Context::ReportEvent); detail from the block
//   time_event     a block's time event (a Step's edge, a delay's instants); sample hits are
//                  not listed, they are the diagram's clock
//   stop           the Stop that ended the run; detail its message (`failure: ...` with fail)
// Rows are written as the run goes (buffered, as the Scope CSVs), so a failed or interrupted
// run keeps every event it reached.
#pragma once

#include <string>
#include <vector>

namespace wiresim {

struct EventRecord {
  double time = 0;
  std::string block;
  std::string event;
  std::string detail;
};

class EventLog {
 public:
  // Keeps the rows in memory (records()).
  EventLog() = default;
  // Writes them to `path` instead, created or truncated now; throws DiagramError when it
  // cannot.
  explicit EventLog(const std::string& path);
  ~EventLog();
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;

  void Add(double time, const std::string& block, const std::string& event,
           const std::string& detail = "");
  const std::vector<EventRecord>& records() const { return records_; }
  const std::string& path() const { return path_; }
  // Writes out what is buffered; throws std::runtime_error on a write error.
  void Flush();

 private:
  std::vector<EventRecord> records_;
  std::string path_;
  int fd_ = -1;
  std::string buffer_;
};

// A CSV field: quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string QuoteCsvField(const std::string& text);

}  // namespace wiresim
