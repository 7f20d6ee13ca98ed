#pragma once
// The timeline: transport (play, pause, loop, step, jump to start / end), the shot's frame
// rate and range, and a ruler to scrub on that shows the keys of the current node (or of
// the scene, when no node is current).
//
// Scrubbing and playing set DocumentSession::setCurrentFrame (not an edit: the preview
// follows, nothing goes into the undo history). Frame rate, frame range and keys are
// edits of the document (undoable): I sets keys at the current frame, Delete removes the
// selected keys (or those at the current frame), dragging key markers moves them in whole
// frames (one undo step per drag).
//
// Which channels I keys: the owner's animated channels; when it has none, every number
// parameter of the node (alpha_view ... intensity, gamma, ...), or for the scene its
// camera and light channels.

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <QElapsedTimer>
#include <QWidget>

#include "glint/anim/curve.hpp"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;
class QTimer;
class QToolButton;

namespace glint::ui {

class DocumentSession;
class Timeline;

// The strip with frame numbers, the shot's range, key markers and the current frame.
class TimelineRuler : public QWidget {
    Q_OBJECT
public:
    explicit TimelineRuler(Timeline& timeline, QWidget* parent = nullptr);

    // Frame <-> x in widget coordinates over the frames shown.
    double xOfFrame(double frame) const;
    double frameOfX(double x) const;
    // The point of the key marker at `frame` (for tests and hit testing).
    QPoint keyMarkerPos(double frame) const;
    QSize sizeHint() const override;
    QSize minimumSizeHint() const override;

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    bool event(QEvent* event) override;

private:
    void shownRange(double& first, double& last) const;

    Timeline& timeline_;
    enum class Drag { None, Scrub, Keys } drag_ = Drag::None;
    double dragFrom_ = 0.0;
};

class Timeline : public QWidget {
    Q_OBJECT
public:
    explicit Timeline(DocumentSession& session, QWidget* parent = nullptr);
    ~Timeline() override;

    DocumentSession& session() const { return session_; }
    TimelineRuler* ruler() const { return ruler_; }

    // --- transport --------------------------------------------------------------------
    void play();
    void pause();   // stops on the nearest whole frame
    void togglePlay();
    bool isPlaying() const { return playing_; }
    void setLoop(bool on);
    bool loop() const { return loop_; }
    void stepForward();
    void stepBackward();
    void jumpToStart();
    void jumpToEnd();
    // Sets the current frame to `frame` rounded to a whole frame.
    void scrubTo(double frame);
    // Moves the playhead `seconds` of real time on at the document's fps (what the play
    // timer calls); at the range's end it wraps (loop) or stops.
    void advance(double seconds);

    // --- time settings (undoable) -----------------------------------------------------
    bool setFps(double fps);
    bool setFrameRange(int start, int end);

    // --- keys (undoable) --------------------------------------------------------------
    // Whose keys are shown and set: the current node, else the scene (the empty string).
    std::string keyOwner() const;
    // The channels I would key now (see the header comment).
    std::vector<std::string> keyChannels() const;
    // The times that have a key in any of the owner's animated channels, sorted.
    std::vector<double> keyTimes() const;
    // Keys every keyChannels() channel at the current (whole) frame; returns how many.
    int setKey();
    // Removes the keys at the selected times, or at the current frame when none are
    // selected; returns how many keys were removed.
    int deleteKeys();
    // Moves every key at the times in `times` by `delta` frames; false (nothing changes)
    // when a key would land on another key. `interaction`: see DocumentSession::edit.
    bool moveKeys(const std::set<double>& times, double delta, std::uint64_t interaction = 0);

    const std::set<double>& selectedKeyTimes() const { return selected_; }
    void setSelectedKeyTimes(std::set<double> times);

    QString statusMessage() const { return status_; }

signals:
    void playingChanged(bool playing);

private:
    friend class TimelineRuler;
    void refresh();
    void setStatus(const QString& message);
    void tick();
    // Key drags from the ruler.
    void beginKeyDrag();
    void dragKeys(double delta);

    DocumentSession& session_;
    TimelineRuler* ruler_;
    QToolButton* playButton_;
    QToolButton* loopButton_;
    QDoubleSpinBox* frameSpin_;
    QDoubleSpinBox* fpsSpin_;
    QSpinBox* startSpin_;
    QSpinBox* endSpin_;
    QLabel* statusLabel_;
    QTimer* timer_;
    QElapsedTimer clock_;
    qint64 lastTick_ = 0;
    double playTime_ = 0.0;     // the playhead while playing, in frames (may pass `end`)
    double shownFrame_ = 0.0;   // the frame advance() last set
    bool playing_ = false;
    bool loop_ = true;
    bool updating_ = false;
    std::set<double> selected_;
    QString status_;
    // The key drag in progress: the owner's curves when it started.
    std::map<std::string, Curve, std::less<>> dragCurves_;
    std::set<double> dragTimes_;
    std::uint64_t dragInteraction_ = 0;
};

}  // namespace glint::ui
