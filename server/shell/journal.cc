#include "server/shell/journal.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "server/engine/engine.h"
#include "server/shell/resume_json.h"

namespace kvp::server {

namespace {

using nlohmann::json;

// Requests are named by (client_id, request_id); the journal keys them the same way.
std::string key_of(const msg::ExecutionStatus& s) {
  return to_string(RequestKey{s.client_id, s.request_id});
}

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

std::string progress_line(const msg::ExecutionStatus& s) {
  return dump(json{{"event", "progress"}, {"status", resumable_to_json(s)}});
}
std::string request_line(const msg::PlanRequest& r) {
  return dump(json{{"event", "request"}, {"request", request_to_json(r)}});
}

std::string ended_line(const msg::ExecutionStatus& s, uint64_t fingerprint) {
  return json{{"event", "ended"},
              {"request_id", s.request_id},
              {"client_id", s.client_id},
              {"state", static_cast<int>(s.state)},
              {"revision", s.revision},
              {"reason", s.reason},
              {"fingerprint", fmt::format("{:016x}", fingerprint)}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string epoch_line(int32_t epoch) { return dump(json{{"event", "epoch"}, {"epoch", epoch}}); }

msg::ExecutionStatus status_of(const json& j) {
  msg::ExecutionStatus s;
  s.request_id = j.at("request_id").get<std::string>();
  s.client_id = j.value("client_id", "");
  s.revision = j.value("revision", 0u);
  s.reason = j.value("reason", "");
  const int state = j.value("state", static_cast<int>(msg::RequestState::kAborted));
  s.state = state >= 0 && state <= msg::kRequestStateMax ? static_cast<msg::RequestState>(state)
                                                         : msg::RequestState::kAborted;
  return s;
}

}  // namespace

std::expected<Journal, std::string> Journal::open(const std::string& path, size_t kept,
                                                  Recovered* recovered) {
  Journal j(path, kept);
  Recovered r;
  std::map<std::string, msg::ExecutionStatus> live;
  std::map<std::string, msg::PlanRequest> live_requests;
  std::deque<msg::ExecutionStatus> ended;
  std::deque<uint64_t> fingerprints;
  if (std::ifstream in(path); in) {
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      try {
        const json e = json::parse(line);
        const auto event = e.at("event").get<std::string>();
        if (event == "request") {
          auto r = request_from_json(e.at("request"));
          const auto key = to_string(RequestKey{r.client_id, r.request_id});
          live_requests[key] = r;
          j.live_[key].request_line = line;
          continue;
        }
        if (event == "progress") {
          auto st = resumable_from_json(e.at("status"));
          live[key_of(st)] = st;
          j.live_[key_of(st)].progress_line = line;
          continue;
        }
        if (event == "epoch") {
          r.epoch = std::max(r.epoch, e.at("epoch").get<int32_t>());
          j.epoch_line_ = epoch_line(r.epoch);
          continue;
        }
        auto s = status_of(e);
        if (s.request_id.empty()) throw std::runtime_error("no request_id");
        if (event == "started") {  // an older journal's line
          live[key_of(s)] = s;
          j.live_[key_of(s)].progress_line = line;
        } else if (event == "ended") {
          live.erase(key_of(s));
          live_requests.erase(key_of(s));
          j.live_.erase(key_of(s));
          if (!msg::is_terminal(s.state)) s.state = msg::RequestState::kAborted;
          const uint64_t fp = std::stoull(e.value("fingerprint", std::string("0")), nullptr, 16);
          ended.push_back(s);
          fingerprints.push_back(fp);
          j.ended_.push_back({key_of(s), ended_line(s, fp)});
          if (ended.size() > kept) {
            ended.pop_front();
            fingerprints.pop_front();
            j.ended_.pop_front();
          }
        } else {
          throw std::runtime_error("unknown event '" + event + "'");
        }
      } catch (const std::exception& e) {
        ++r.skipped_lines;
        spdlog::warn("journal {}: skipped a line ({}): {}", path, e.what(), line.substr(0, 80));
      }
    }
  }
  if (!j.rewrite()) return std::unexpected(fmt::format("journal {}: cannot write it", path));
  r.ended.assign(ended.begin(), ended.end());
  r.fingerprints.assign(fingerprints.begin(), fingerprints.end());
  for (auto& [id, s] : live) {
    auto req = live_requests.find(id);
    r.interrupted_requests.push_back(
        req == live_requests.end() ? std::nullopt : std::optional<msg::PlanRequest>(req->second));
    r.interrupted.push_back(std::move(s));
  }
  if (recovered) *recovered = std::move(r);
  return j;
}

bool Journal::rewrite() {
  out_.close();
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream o(tmp, std::ios::trunc);
    if (!o) return false;
    if (!epoch_line_.empty()) o << epoch_line_ << '\n';
    for (const auto& [id, line] : ended_) o << line << '\n';
    for (const auto& [id, l] : live_) {
      if (!l.request_line.empty()) o << l.request_line << '\n';
      if (!l.progress_line.empty()) o << l.progress_line << '\n';
    }
    o.flush();
    if (!o) return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path_, ec);
  if (ec) return false;
  lines_ = ended_.size() + 2 * live_.size() + (epoch_line_.empty() ? 0 : 1);
  out_.open(path_, std::ios::app);
  return static_cast<bool>(out_);
}

void Journal::append(const std::string& line) {
  out_ << line << '\n';
  out_.flush();
  if (!out_) {
    spdlog::error("journal {}: write failed; a restart may forget this request", path_);
    out_.clear();
    return;
  }
  ++lines_;
  // Every request adds a few lines per step; rewriting keeps the file to a few times what is
  // remembered.
  if (lines_ > 4 * (kept_ + 8 * live_.size()) + 64 && !rewrite()) {
    spdlog::error("journal {}: rewrite failed", path_);
  }
}

void Journal::progress(const msg::ExecutionStatus& s, const msg::PlanRequest* request) {
  auto& live = live_[key_of(s)];
  if (live.request_line.empty() && request != nullptr) {
    live.request_line = request_line(*request);
    append(live.request_line);
  }
  auto line = progress_line(s);
  if (live.progress_line == line) return;
  live.progress_line = line;  // a later line for the same request replaces the earlier
  append(line);
}

void Journal::claimed(int32_t epoch) {
  epoch_line_ = epoch_line(epoch);
  append(epoch_line_);
}

void Journal::ended(const msg::ExecutionStatus& s, uint64_t fingerprint) {
  live_.erase(key_of(s));
  auto line = ended_line(s, fingerprint);
  ended_.push_back({key_of(s), line});
  if (ended_.size() > kept_) ended_.pop_front();
  append(line);
}

}  // namespace kvp::server
