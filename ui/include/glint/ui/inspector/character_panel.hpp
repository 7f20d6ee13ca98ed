#pragma once
// The character's panel (docs/studio.md, docs/characters.md): which joint is the head (a
// list of the character's joints, the automatic choice shown first), which axis of the
// head frame is the front, and tick boxes for the sub-meshes that get the highlight. Each
// choice is an undoable edit of the document's scene.head / scene.front / scene.hair, so it
// is saved with the preset and glint render / bake use it.

#include <QWidget>

class QComboBox;
class QLabel;
class QListWidget;

namespace glint::ui {

class DocumentSession;

class CharacterPanel : public QWidget {
    Q_OBJECT
public:
    explicit CharacterPanel(DocumentSession* session, QWidget* parent = nullptr);

    QComboBox* headList() const { return head_; }
    QComboBox* frontList() const { return front_; }
    QListWidget* hairList() const { return hair_; }

private:
    void refresh();
    void headChosen(int index);
    void frontChosen(int index);
    void hairTicked();

    DocumentSession* session_;
    QLabel* summary_ = nullptr;
    QComboBox* head_ = nullptr;
    QComboBox* front_ = nullptr;
    QListWidget* hair_ = nullptr;
    bool refreshing_ = false;
};

}  // namespace glint::ui
