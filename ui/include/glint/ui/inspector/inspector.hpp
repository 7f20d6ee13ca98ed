#pragma once
// The inspector: the parameters of the current node (the session's current node, else the
// first highlight layer), then the guide sphere and the toon shading the document
// evaluates, each with sliders and spin boxes, colour pickers and choices. Every change is
// an undoable edit (a slider drag is one step) and shows in the preview at once.
//
// Each animatable value has a key button with four states (docs/studio.md):
//   none      not animated                       (hollow grey diamond)
//   animated  animated, no key at this frame      (hollow green diamond)
//   keyed     a key at this frame                 (filled yellow diamond)
//   changed   changed here but not keyed yet      (filled orange diamond)
// Clicking keys the value at the current frame (or removes the key there when keyed).
// Editing an animated value between keys makes it "changed": the preview shows it, and it
// is dropped when the frame changes unless keyed.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <QScrollArea>
#include <QString>

class QVBoxLayout;
class QToolButton;

namespace glint::ui {

class DocumentSession;

class Inspector : public QScrollArea {
    Q_OBJECT
public:
    enum class KeyState { None, Animated, Keyed, Changed };

    explicit Inspector(DocumentSession* session, QWidget* parent = nullptr);
    ~Inspector() override;

    // The node shown first (see above).
    QString targetNode() const;
    // The nodes shown, in order.
    std::vector<std::string> shownNodes() const;

    // The state of a channel ("alpha_view", "color.r") of a node.
    KeyState keyState(const std::string& node, const std::string& channel) const;
    // Sets a channel's value the way the widgets do (static value, existing key at this
    // frame, or a pending "changed" value).
    void setChannelValue(const std::string& node, const std::string& channel, double value,
                         std::uint64_t interaction = 0);
    // The key button's action for the given channels (all components of a colour).
    void toggleKey(const std::string& node, const std::vector<std::string>& channels);

    static QString keyStateName(KeyState s);   // "none", "animated", "keyed", "changed"

signals:
    // Why an edit was refused (the value stays as the document has it).
    void statusMessage(const QString& text);

private:
    struct Row;
    void rebuild();
    void refresh();
    QString structureKey() const;
    void addSection(QVBoxLayout* layout, const std::string& node);

    DocumentSession* session_;
    QWidget* body_ = nullptr;
    QString builtFor_;
    std::vector<Row> rows_;
    bool refreshing_ = false;
};

}  // namespace glint::ui
