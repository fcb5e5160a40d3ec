#pragma once
// The server's journal: what must survive a restart. Transient-local DDS history dies with its
// writer, so without it a restarted server forgets which requests it finished, and would run
// again a request that a client's writer still offers (double execution), and never tell the
// clients of the requests it was running that they ended.
//
// One JSON object per line, appended and flushed as requests start, make progress and end:
//
//   {"event":"request","request":{...the PlanRequest...}}
//   {"event":"progress","status":{...resumable status: server/shell/resume_json.h...}}
//   {"event":"ended","request_id":"c/1","client_id":"c","state":4,"revision":1,"reason":""}
//   {"event":"epoch","epoch":61234567}
//
// (state: the wire's REQUEST_* value; "started" lines of older journals are still read). A
// progress line is written whenever the resumable part of a live request's status changes:
// before each step's command is sent (its command in flight) and after each step that ran.
// open() reads the file back: the ended requests (the last `kept`) and the ones started but
// never ended, with their request and last progress, which a restarted server resumes. It then
// rewrites the file with just those, and rewrites it again whenever it has grown to several times
// that, so the file stays bounded. A line that does not parse (a torn last line after a crash) is
// skipped and counted. The epoch line records the leadership epoch a run claimed: a restarted
// server claims above it (its writers must be stronger than the dead run's, which peers keep
// for that run's participant lease).
//
// Not thread-safe: the server's I/O thread owns it.

#include <cstddef>
#include <deque>
#include <expected>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "idl/msg/types.h"

namespace kvp::server {

class Journal {
 public:
  struct Recovered {
    std::vector<msg::ExecutionStatus> ended;  ///< oldest first, at most `kept`
    std::vector<uint64_t> fingerprints;       ///< of `ended`'s requests (0: not journaled)
    std::vector<msg::ExecutionStatus>
        interrupted;  ///< started, never ended: the last progress (resumable status)
    std::vector<std::optional<msg::PlanRequest>> interrupted_requests;  ///< of `interrupted`
    size_t skipped_lines = 0;  ///< lines that did not parse
    int32_t epoch = 0;         ///< the highest epoch an earlier run claimed (0: none journaled)
  };

  /// Opens (creating it if missing) the journal at `path`, remembering the last `kept` ended
  /// requests. Errors name the file and what failed.
  static std::expected<Journal, std::string> open(const std::string& path, size_t kept,
                                                  Recovered* recovered = nullptr);

  /// A live request's status: its request is journaled once (`request`, when given and not
  /// yet journaled), its resumable status whenever it differs from the last one journaled.
  void progress(const msg::ExecutionStatus& s, const msg::PlanRequest* request);
  /// A request ended; `fingerprint` (Engine::fingerprint) lets a restarted server tell a
  /// re-delivery of it from a different request under its name.
  void ended(const msg::ExecutionStatus& s, uint64_t fingerprint = 0);

  /// This run became active with `epoch` (kept across rewrites).
  void claimed(int32_t epoch);

  const std::string& path() const { return path_; }
  /// Lines in the file now (after open: what it was rewritten with).
  size_t lines() const { return lines_; }

 private:
  Journal(std::string path, size_t kept) : path_(std::move(path)), kept_(kept) {}
  bool rewrite();  // the file := live requests + the last kept ended ones
  void append(const std::string& line);

  std::string path_;
  size_t kept_;
  std::ofstream out_;
  size_t lines_ = 0;
  struct Live {
    std::string request_line, progress_line;
  };
  std::string epoch_line_;            // the last "epoch" line, if any
  std::map<std::string, Live> live_;  // (client_id, request_id) -> its lines
  std::deque<std::pair<std::string, std::string>>
      ended_;  // ((client_id, request_id), "ended" line), oldest first
};

}  // namespace kvp::server
