#include "session_controller.h"

#include "file_dialog.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace spin::app {

SessionController::SessionController(std::string recoveryPath, double autosaveSeconds, Document& document,
                                     Messages& messages, RecentFiles& recent, SessionHost& host)
    : recoveryPath_(std::move(recoveryPath)), autosaveSeconds_(autosaveSeconds), doc_(document), messages_(messages),
      recent_(recent), host_(host), autosaver_(std::make_unique<TaskWorker>(true)) {}

SessionController::~SessionController() {
  finish();
}

void SessionController::finish() {
  waitForAutosave(); // a write in flight would otherwise bring the file back after its removal
  if (wroteRecovery_ && !recoveryPath_.empty()) {
    std::error_code ec;
    fs::remove(recoveryPath_, ec);
    wroteRecovery_ = false;
  }
}

void SessionController::markSaved() {
  doc_.dirty = false;
  savedEdits_ = doc_.editCount;
  autosavePending_ = false;
}

Status SessionController::save(const std::string& path) {
  Status s = doc_.loaded() ? Status::success() : Status::invalid("nothing to save: open a mesh first");
  if (s.ok()) s = writeSession(path, host_.sessionData());
  if (!s.ok()) {
    messages_.error(s.message);
    return s;
  }
  path_ = absoluteOrSame(path);
  markSaved();
  removeOwnRecovery(); // everything is in the session now
  const Status r = recent_.add(path_);
  if (!r.ok()) messages_.warning(r.message);
  messages_.info("session saved to " + path);
  return s;
}

void SessionController::saveOrAsk() {
  if (!path_.empty())
    shownToUser(save(path_));
  else
    host_.askSessionPath([this](const std::string& chosen) { shownToUser(save(chosen)); });
}

Status SessionController::prepare(const std::string& path, const SessionSchema& schema, SessionData& d,
                                  PreparedMesh& prepared, const std::function<bool(const char*)>& progress) {
  Status s = readSession(path, d, schema);
  if (s.ok()) {
    s = prepareMesh(d.meshPath, prepared, progress, d.repair); // the session's repair, made again on the file
    if (!s.ok() && s.code != StatusCode::Cancelled)
      s.message = fileName(path) + ": its mesh cannot be opened: " + s.message;
  }
  if (s.ok() && (prepared.mesh->nFaces() != d.nFaces || prepared.mesh->nVertices() != d.nVertices))
    s = Status::invalid(fileName(path) + ": its mesh " + d.meshPath + " has " +
                        std::to_string(prepared.mesh->nVertices()) + " vertices and " +
                        std::to_string(prepared.mesh->nFaces()) + " faces, the session was saved with " +
                        std::to_string(d.nVertices) + " and " + std::to_string(d.nFaces));
  return s;
}

Status SessionController::open(const std::string& path) {
  SessionData d;
  PreparedMesh prepared;
  const Status s = prepare(path, host_.sessionSchema(), d, prepared);
  if (!s.ok()) {
    messages_.error(s.message); // the open document stays as it was
    messages_.alert(s.message);
    return s;
  }
  finishOpen(path, std::move(d), std::move(prepared));
  return Status::success();
}

void SessionController::finishOpen(const std::string& path, SessionData d, PreparedMesh prepared) {
  host_.applySession(std::move(d), std::move(prepared));
  path_ = absoluteOrSame(path);
  markSaved();
  const Status r = recent_.add(path_);
  if (!r.ok()) messages_.warning(r.message);
  messages_.info("session " + fileName(path) + " opened");
}

// === Autosave

Status SessionController::autosaveNow() {
  if (recoveryPath_.empty() || !doc_.loaded() || !doc_.dirty) return Status::success();
  waitForAutosave(); // one writer of the recovery file at a time
  std::error_code ec;
  fs::create_directories(fs::path(recoveryPath_).parent_path(), ec);
  const std::uint64_t edits = doc_.editCount;
  const Status s = writeSession(recoveryPath_, host_.sessionData());
  autosavedAt_ = std::chrono::steady_clock::now();
  if (s.ok()) {
    wroteRecovery_ = true;
    autosavePending_ = false;
    savedEdits_ = edits;
  } else {
    messages_.warning("autosave failed: " + s.message);
  }
  return s;
}

void SessionController::pollAutosave() {
  std::optional<TaskWorker::Finished> done = autosaver_->takeFinished();
  if (!done || done->generation != autosaveRequest_) return;
  autosaveRequest_ = 0;
  if (done->error.empty()) {
    wroteRecovery_ = true;
    if (savedEdits_ < autosaveEdits_) savedEdits_ = autosaveEdits_;
    if (doc_.editCount == autosaveEdits_) autosavePending_ = false;
  } else {
    messages_.warning("autosave failed: " + done->error);
  }
}

void SessionController::waitForAutosave() {
  while (autosaver_->busy()) {
    pollAutosave();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  pollAutosave();
}

void SessionController::tick(bool busy) {
  pollAutosave();
  const auto now = std::chrono::steady_clock::now();
  const auto seconds = [&](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(now - t).count();
  };
  // The autosave clock starts at the first edit the disk does not have.
  if (doc_.dirty && doc_.editCount != savedEdits_ && !autosavePending_) {
    autosavePending_ = true;
    editedAt_ = now;
  }
  // The edit is at most autosaveSeconds old when it reaches the disk; a failed write retries later.
  if (autosavePending_ && !busy && !recoveryPath_.empty() && !autosaver_->busy() && doc_.loaded() && doc_.dirty &&
      seconds(editedAt_) >= autosaveSeconds_ && seconds(autosavedAt_) >= autosaveSeconds_ / 2) {
    auto snapshot = std::make_shared<SessionData>(host_.sessionData()); // rho and mask copied: edits go on
    const std::string path = recoveryPath_;
    autosaveEdits_ = doc_.editCount;
    autosavedAt_ = now;
    autosavePending_ = false;
    autosaveRequest_ = autosaver_->submit([snapshot, path](const CancelToken&, TaskProgress& progress) {
      progress.set(0.0, "autosave");
      std::error_code ec;
      std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
      const Status s = writeSession(path, *snapshot);
      return s.ok() ? std::string() : s.message;
    });
  }
}

// === Recovery

void SessionController::checkForRecovery() {
  offered_.clear();
  orphans_ = 0;
  if (recoveryPath_.empty()) return;
  std::error_code ec;
  const fs::path own(recoveryPath_);
  fs::file_time_type newest{};
  for (fs::directory_iterator it(own.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (it->path() != own && (name.rfind("recovery", 0) != 0 || it->path().extension() != kSessionExtension)) continue;
    std::error_code e;
    if (!fs::is_regular_file(it->path(), e)) continue;
    bool orphan = it->path() == own; // this run has not written it: an earlier run with the same path did
    if (!orphan) {
      const std::size_t dash = name.find('-');
      const long pid = dash == std::string::npos ? 0 : std::strtol(name.c_str() + dash + 1, nullptr, 10);
      orphan = pid <= 0 || (pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH);
    }
    if (!orphan) continue; // another editor that runs now: its file is its own
    ++orphans_;
    const fs::file_time_type t = fs::last_write_time(it->path(), e);
    if (offered_.empty() || t > newest) offered_ = it->path().string(), newest = t;
  }
  if (offered_.empty()) return;
  if (fs::exists(own, ec)) {
    // This run's path holds an earlier run's work (an old unnumbered file): this run autosaves beside it.
    recoveryPath_ =
        (own.parent_path() / (own.stem().string() + "-" + std::to_string(::getpid()) + own.extension().string()))
            .string();
  }
  offeredDescription_ = describeOffered();
  recoveryOffered_ = true;
  openRecoveryPopup_ = true;
}

std::string SessionController::describeOffered() const {
  if (offered_.empty()) return "";
  SessionData d;
  const std::string mesh = readSession(offered_, d).ok() ? fileName(d.meshPath) : std::string("an unreadable session");
  std::error_code ec;
  const auto t = fs::last_write_time(offered_, ec);
  std::string when = "at an unknown time";
  if (!ec) {
    const auto sys = std::chrono::system_clock::now() + (t - fs::file_time_type::clock::now());
    const std::time_t tt = std::chrono::system_clock::to_time_t(sys);
    char buf[64];
    if (std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M", std::localtime(&tt))) when = std::string("at ") + buf;
  }
  return mesh + ", autosaved " + when;
}

Status SessionController::recover() {
  recoveryOffered_ = false;
  if (offered_.empty()) return Status::invalid("there is no recovery file to recover");
  const Status s = open(offered_);
  if (!s.ok()) return s;
  warnOnFailure(messages_, recent_.remove(offered_));
  // The recovered work is this run's now: its file becomes this run's recovery file (a clean exit removes it).
  std::error_code ec;
  if (offered_ != recoveryPath_) {
    fs::rename(offered_, recoveryPath_, ec);
    if (ec) fs::remove(offered_, ec);
  }
  wroteRecovery_ = true;
  offered_.clear();
  path_.clear(); // the recovered work belongs to no file yet
  doc_.markEdited();
  messages_.info("recovered the unsaved work of an earlier run");
  return s;
}

void SessionController::postponeRecovery() {
  recoveryOffered_ = false; // the file stays for the next start; this run autosaves to its own file
  messages_.info("the earlier run's recovery file is kept for the next start (" + offered_ + ")");
}

void SessionController::discardRecovery() {
  recoveryOffered_ = false;
  if (offered_.empty()) return;
  std::error_code ec;
  if (offered_ == recoveryPath_) waitForAutosave();
  fs::remove(offered_, ec);
  if (offered_ == recoveryPath_) wroteRecovery_ = false;
  offered_.clear();
}

void SessionController::removeOwnRecovery() {
  if (recoveryPath_.empty()) return;
  waitForAutosave();
  std::error_code ec;
  fs::remove(recoveryPath_, ec);
  wroteRecovery_ = false;
}

// === The unsaved-changes prompt

void SessionController::confirmThen(std::function<void()> then) {
  if (!doc_.dirty) {
    then();
    return;
  }
  prompt_ = std::make_unique<std::function<void()>>(std::move(then));
  openPrompt_ = true;
}

void SessionController::answerPrompt(int answer) {
  if (!prompt_) return;
  std::function<void()> then = std::move(*prompt_);
  prompt_.reset();
  if (answer == 0) {
    if (!path_.empty()) {
      if (save(path_).ok()) then();
    } else {
      host_.askSessionPath([this, then](const std::string& chosen) {
        if (save(chosen).ok()) then();
      });
    }
  } else if (answer == 1) {
    removeOwnRecovery();
    markSaved(); // nothing to save any more
    then();
  }
}

} // namespace spin::app
