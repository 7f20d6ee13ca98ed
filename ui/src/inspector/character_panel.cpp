// The character's panel: head joint, front axis, hair sub-meshes (character_panel.hpp).
#include "glint/ui/inspector/character_panel.hpp"

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QListWidget>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "glint/error.hpp"
#include "glint/graph/character_rig.hpp"
#include "glint/graph/scene.hpp"
#include "glint/ui/document/document_session.hpp"

namespace glint::ui {

namespace {

constexpr FrontAxis kAxes[] = {FrontAxis::PlusZ, FrontAxis::MinusZ, FrontAxis::PlusX,
                               FrontAxis::MinusX, FrontAxis::PlusY, FrontAxis::MinusY};

// A sub-mesh's name as a glob that matches only itself.
std::string literalPattern(const std::string& name) {
    std::string out;
    for (const char c : name) {
        if (c == '*' || c == '?' || c == '[' || c == ']') out += std::string("[") + c + "]";
        else out += c;
    }
    return out;
}

}  // namespace

CharacterPanel::CharacterPanel(DocumentSession* session, QWidget* parent) : QWidget(parent), session_(session) {
    setObjectName(QStringLiteral("characterPanel"));
    auto* layout = new QVBoxLayout(this);
    summary_ = new QLabel(this);
    summary_->setWordWrap(true);
    summary_->setObjectName(QStringLiteral("characterSummary"));
    layout->addWidget(summary_);
    auto* form = new QFormLayout;
    head_ = new QComboBox(this);
    head_->setObjectName(QStringLiteral("headJoint"));
    head_->setToolTip(tr("The joint whose world transform is the model frame: θ, O and p − O ride it (scene.head)"));
    front_ = new QComboBox(this);
    front_->setObjectName(QStringLiteral("frontAxis"));
    front_->setToolTip(tr("Which axis of the head frame the character faces (scene.front)"));
    form->addRow(tr("Head"), head_);
    form->addRow(tr("Front"), front_);
    layout->addLayout(form);
    layout->addWidget(new QLabel(tr("Hair (gets the highlight):"), this));
    hair_ = new QListWidget(this);
    hair_->setObjectName(QStringLiteral("hairSubMeshes"));
    hair_->setToolTip(tr("Tick the sub-meshes that get the highlight (scene.hair); the others get the toon diffuse"));
    layout->addWidget(hair_, 1);

    connect(head_, qOverload<int>(&QComboBox::activated), this, &CharacterPanel::headChosen);
    connect(front_, qOverload<int>(&QComboBox::activated), this, &CharacterPanel::frontChosen);
    connect(hair_, &QListWidget::itemChanged, this, [this] { hairTicked(); });
    connect(session_, &DocumentSession::meshChanged, this, &CharacterPanel::refresh);
    connect(session_, &DocumentSession::documentChanged, this, &CharacterPanel::refresh);
    refresh();
}

void CharacterPanel::refresh() {
    refreshing_ = true;
    const QSignalBlocker b1(head_), b2(front_), b3(hair_);
    head_->clear();
    front_->clear();
    hair_->clear();
    const Character* c = session_->character();
    const CharacterRig* rig = session_->rig();
    setEnabled(c != nullptr && rig != nullptr);
    if (!c || !rig) {
        summary_->setText(tr("No character: File ▸ Open Character… (glTF/GLB, VRM, FBX, PMX)"));
        refreshing_ = false;
        return;
    }
    const Scene& scene = session_->document().scene;
    QStringList lines;
    lines << tr("%1: %n joint(s), %2 sub-mesh(es), %3", nullptr, static_cast<int>(c->jointNames().size()))
                 .arg(QString::fromStdString(c->file.filename().string()))
                 .arg(c->mesh.subMeshes.size())
                 .arg(rig->animated() ? tr("animated") : tr("still"));
    for (const std::string& line : rig->choices()) lines << QString::fromStdString(line);
    if (!session_->rigProblem().isEmpty()) lines << tr("Not used: %1").arg(session_->rigProblem());
    summary_->setText(lines.join(QLatin1Char('\n')));

    // Head: the automatic choice (a VRM's head, or none) first, then every joint.
    QString automatic = tr("(none: the world is the model frame)");
    if (c->vrm && c->vrm->headNode) automatic = tr("(automatic: %1, VRM humanoid)").arg(QString::fromStdString(c->nodes[*c->vrm->headNode].name));
    head_->addItem(automatic, QString());
    for (const std::string& j : c->jointNames()) head_->addItem(QString::fromStdString(j), QString::fromStdString(j));
    head_->setCurrentIndex(scene.head ? std::max(0, head_->findData(QString::fromStdString(*scene.head))) : 0);

    front_->addItem(tr("(automatic: %1)").arg(QString::fromStdString(std::string(frontAxisName(
                        c->vrm ? (c->vrm->version == 1 ? FrontAxis::PlusZ : FrontAxis::MinusZ) : FrontAxis::PlusZ)))),
                    -1);
    for (int k = 0; k < 6; ++k) front_->addItem(QString::fromStdString(std::string(frontAxisName(kAxes[k]))), k);
    front_->setCurrentIndex(scene.front ? static_cast<int>(*scene.front) + 1 : 0);

    for (std::size_t i = 0; i < c->mesh.subMeshes.size(); ++i) {
        const SubMesh& s = c->mesh.subMeshes[i];
        QString text = QString::fromStdString(s.name);
        if (!s.material.empty()) text += tr("  (material %1)").arg(QString::fromStdString(s.material));
        auto* item = new QListWidgetItem(text, hair_);
        item->setData(Qt::UserRole, QString::fromStdString(s.name));
        item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
        item->setCheckState(rig->isHair(i) ? Qt::Checked : Qt::Unchecked);
    }
    refreshing_ = false;
}

void CharacterPanel::headChosen(int index) {
    if (refreshing_) return;
    const QString joint = head_->itemData(index).toString();
    try {
        session_->edit(tr("Head bone"), [&](Document& d) {
            if (joint.isEmpty()) {
                d.scene.head.reset();
            } else {
                d.scene.head = joint.toStdString();
                // The head gives the model frame: no model transform of its own.
                d.scene.model = ModelTransform{};
                std::erase_if(d.scene.animation, [](const auto& e) { return e.first.rfind("model.", 0) == 0; });
            }
        });
    } catch (const InputError&) {
        refresh();
    }
}

void CharacterPanel::frontChosen(int index) {
    if (refreshing_) return;
    const int k = front_->itemData(index).toInt();
    session_->edit(tr("Front axis"), [&](Document& d) {
        if (k < 0) d.scene.front.reset();
        else d.scene.front = kAxes[k];
    });
}

void CharacterPanel::hairTicked() {
    if (refreshing_) return;
    std::string patterns;
    int ticked = 0;
    for (int i = 0; i < hair_->count(); ++i) {
        const QListWidgetItem* item = hair_->item(i);
        if (item->checkState() != Qt::Checked) continue;
        ++ticked;
        patterns += (patterns.empty() ? "" : ", ") + literalPattern(item->data(Qt::UserRole).toString().toStdString());
    }
    session_->edit(tr("Hair sub-meshes"), [&](Document& d) {
        if (ticked == 0) d.scene.hair.reset();                 // none ticked: the automatic choice
        else if (ticked == hair_->count()) d.scene.hair = "*";  // every sub-mesh
        else d.scene.hair = patterns;
    });
}

}  // namespace glint::ui
