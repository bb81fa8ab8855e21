#pragma once
// Sessions around the document: saving and opening `.spinpaint` files (session.h), the unsaved-changes prompt,
// autosave to a recovery file while there are unsaved changes, and recovery after a run that did not end
// cleanly. What a session holds of each part of the editor is gathered and applied by the host (the editor),
// so this file knows the files and the rules, not the parts.

#include "document.h"
#include "file_dialog.h"
#include "messages.h"
#include "session.h"

#include "spin/jobs/task_worker.h"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>

namespace spin::app {

/// Where sessions come from and go to.
class SessionHost {
public:
  virtual ~SessionHost() = default;
  /// Everything a session holds, as the editor is now.
  virtual SessionData sessionData() const = 0;
  /// Puts a session in place: its prepared mesh, rho and every setting (and solves).
  virtual void applySession(SessionData session, PreparedMesh mesh) = 0;
  /// The sections a session holds besides the document's fields: the tools', by id.
  virtual const SessionSchema& sessionSchema() const = 0;
  /// Asks the user for a session file to save to (a Save dialog); `then` runs with the chosen path.
  virtual void askSessionPath(std::function<void(const std::string&)> then) = 0;
};

class SessionController {
public:
  SessionController(std::string recoveryPath, double autosaveSeconds, Document& document, Messages& messages,
                    RecentFiles& recent, SessionHost& host);
  /// A clean exit: the recovery file this run wrote has served its purpose (a crash leaves it for the next run).
  ~SessionController();

  /// Writes the session and makes it the document's file (no unsaved changes, no recovery file).
  Status save(const std::string& path);
  /// Saves to the session's file, or asks for one.
  void saveOrAsk();
  /// Reads a session and its mesh; on any failure nothing changes (and an alert names the field).
  Status open(const std::string& path);
  /// open() in two halves: reading and checking the session and its mesh (any thread, touches nothing), then
  /// putting it in place (the UI thread).
  static Status prepare(const std::string& path, const SessionSchema& schema, SessionData& session, PreparedMesh& mesh,
                        const std::function<bool(const char*)>& progress = nullptr);
  void finishOpen(const std::string& path, SessionData session, PreparedMesh mesh);
  /// The session file of the document ("" when it has none).
  const std::string& path() const { return path_; }
  /// A mesh opened on its own belongs to no session.
  void forgetPath() { path_.clear(); }
  /// The document now holds exactly what its file holds (after an open or a save).
  void markSaved();
  /// What the destructor does, now: the autosave in flight finished and this run's recovery file removed.
  void finish();

  // === Autosave
  /// Call once per frame (not while `busy`, e.g. stroking): autosaves when due, from a snapshot of the session
  /// written on a background thread (a million faces of rho take 0.6 s to write as JSON).
  void tick(bool busy);
  /// Writes the recovery file now, on this thread (when there are unsaved changes).
  Status autosaveNow();
  /// A background autosave is being written.
  bool autosaving() const { return autosaver_->busy(); }

  // === Recovery
  /// This run's own recovery file (one per running editor: recovery-PID.spinpaint).
  const std::string& recoveryPath() const { return recoveryPath_; }
  /// Looks for orphaned recovery files (call once at start): in the recovery file's folder, every
  /// recovery*.spinpaint of an editor that no longer runs (its process id is gone; an old unnumbered one; this
  /// run's own path when it is there already). Offers the newest in a modal when there is one.
  void checkForRecovery();
  /// The orphan on offer ("" when none), how many there are, and "MESH, autosaved at TIME" for the modal.
  const std::string& offeredRecovery() const { return offered_; }
  int orphanedRecoveries() const { return orphans_; }
  const std::string& offeredDescription() const { return offeredDescription_; }
  bool recoveryOffered() const { return recoveryOffered_; }
  /// True once after checkForRecovery() found a file: the modal's OpenPopup is due.
  bool takeRecoveryOpening() { return std::exchange(openRecoveryPopup_, false); }
  /// Opens the offered recovery file as unsaved work (it becomes this run's own recovery file).
  Status recover();
  /// Deletes the offered recovery file (the modal's Discard; the next orphan is offered next start).
  void discardRecovery();
  /// "Later": keeps the offered file for the next start; this run autosaves to its own file as usual.
  void postponeRecovery();

  // === The unsaved-changes prompt
  /// Runs `then` now when there are no unsaved changes, else after the prompt (Save, Don't save, Cancel).
  void confirmThen(std::function<void()> then);
  bool promptShown() const { return prompt_ != nullptr; }
  bool takePromptOpening() { return std::exchange(openPrompt_, false); }
  /// The prompt's buttons: 0 save, 1 don't save, 2 cancel.
  void answerPrompt(int answer);

private:
  std::string recoveryPath_;
  double autosaveSeconds_;
  Document& doc_;
  Messages& messages_;
  RecentFiles& recent_;
  SessionHost& host_;
  std::string path_;
  std::uint64_t savedEdits_ = 0; // doc_.editCount the disk (session or recovery file) has
  bool autosavePending_ = false; // edits since the last autosave
  std::chrono::steady_clock::time_point editedAt_{}, autosavedAt_{};
  bool wroteRecovery_ = false; // this run wrote the recovery file (a clean exit removes it)
  bool recoveryOffered_ = false, openRecoveryPopup_ = false;
  std::string offered_;            // an orphaned recovery file on offer
  std::string offeredDescription_; // read once when it is found (the modal shows it every frame)
  std::string describeOffered() const;
  int orphans_ = 0;
  void removeOwnRecovery();                       // everything is saved (or deliberately not): this run's file goes
  std::unique_ptr<std::function<void()>> prompt_; // the action waiting on the prompt
  bool openPrompt_ = false;

  void pollAutosave();
  void waitForAutosave(); // before the recovery file is removed, so a write in flight cannot bring it back
  std::unique_ptr<TaskWorker> autosaver_;
  std::uint64_t autosaveRequest_ = 0, autosaveEdits_ = 0;
};

} // namespace spin::app
