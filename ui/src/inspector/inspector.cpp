// The inspector (glint/ui/inspector/inspector.hpp).
#include "glint/ui/inspector/inspector.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QFrame>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QScrollBar>
#include <QSlider>
#include <QToolButton>
#include <QVBoxLayout>

#include "glint/error.hpp"
#include "glint/graph/evaluate.hpp"
#include "glint/io/image.hpp"
#include "glint/ui/document/document_helpers.hpp"
#include "glint/ui/document/document_session.hpp"
#include "glint/ui/inspector/pose_panel.hpp"

namespace glint::ui {

struct Inspector::Row {
    std::string node;
    std::vector<std::string> channels;
    QToolButton* key = nullptr;
    std::function<void()> refresh;
};

namespace {

constexpr int kSliderSteps = 1000;

struct UiRange {
    double lo, hi;
};

// The slider's range: the type's editor range (ParamSpec::uiMin/uiMax), else the
// parameter's limits, else [-2, 2] on an open side.
UiRange sliderRange(const ParamSpec& spec) {
    const double lo = spec.uiMin ? *spec.uiMin : spec.min.value_or(-2.0);
    const double hi = spec.uiMax ? *spec.uiMax : spec.max.value_or(2.0);
    return {lo, hi};
}

// The name the node type gives its parameter for editors (ParamSpec::displayName).
QString prettyName(const NodeType* type, const std::string& name) {
    const ParamSpec* spec = type ? type->param(name) : nullptr;
    return QString::fromStdString(std::string(spec ? displayNameOf(*spec) : std::string_view(name)));
}

QColor displayColour(const glm::dvec3& linear) {
    const auto enc = [](double x) { return static_cast<float>(srgbEncode(std::clamp(x, 0.0, 1.0))); };
    return QColor::fromRgbF(enc(linear.x), enc(linear.y), enc(linear.z));
}

// "color.r" -> ("color", 0); "alpha_view" -> ("alpha_view", -1).
std::pair<std::string, int> splitChannel(const std::string& channel) {
    const std::size_t dot = channel.find('.');
    if (dot == std::string::npos) return {channel, -1};
    const char c = channel[dot + 1];
    const int index = (c == 'r' || c == 'x') ? 0 : (c == 'g' || c == 'y') ? 1 : 2;
    return {channel.substr(0, dot), index};
}

void setKeyButton(QToolButton* b, Inspector::KeyState s) {
    static const char* const tips[] = {"Not animated: click to key this value at the current frame",
                                       "Animated: click to key this value at the current frame",
                                       "Keyed at this frame: click to remove the key",
                                       "Changed but not keyed: click to key it (changing frame drops it)"};
    static const char* const styles[] = {"color: #8a8d96;", "color: #6fd08c;", "color: #f2d14b;", "color: #ff8c3a;"};
    const auto i = static_cast<std::size_t>(s);
    b->setText(s == Inspector::KeyState::None || s == Inspector::KeyState::Animated ? QStringLiteral("◇")
                                                                                     : QStringLiteral("◆"));
    // Scoped to the button: an unscoped sheet also styles its tooltip (no box, bare text).
    b->setStyleSheet(QStringLiteral("QToolButton { %1 font-size: 15px; border: none; }").arg(QString::fromLatin1(styles[i])));
    b->setToolTip(QObject::tr(tips[i]));
    b->setProperty("keyState", Inspector::keyStateName(s));
}

}  // namespace

Inspector::Inspector(DocumentSession* session, QWidget* parent) : QScrollArea(parent), session_(session) {
    setObjectName(QStringLiteral("inspector"));
    setWidgetResizable(true);
    setFrameShape(QFrame::NoFrame);
    setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    // Focus moving to a field scrolls it into view: vertically only (the rows fit the width;
    // a sideways scroll would clip the labels).
    connect(horizontalScrollBar(), &QScrollBar::valueChanged, this, [this](int v) {
        if (v != 0) horizontalScrollBar()->setValue(0);
    });
    const auto onChange = [this] {
        if (structureKey() != builtFor_) rebuild();
        else refresh();
    };
    // A node moved in the node editor changes no field.
    connect(session_, &DocumentSession::documentEdited, this, [onChange](const DocumentChange& change) {
        if (!change.onlyMoved()) onChange();
    });
    connect(session_, &DocumentSession::currentNodeChanged, this, onChange);
    connect(session_, &DocumentSession::currentFrameChanged, this, [this] { refresh(); });
    connect(session_, &DocumentSession::pendingChanged, this, [this] { refresh(); });
    connect(session_, &DocumentSession::meshChanged, this, [this] { refresh(); });
    rebuild();
}

Inspector::~Inspector() = default;

QString Inspector::keyStateName(KeyState s) {
    switch (s) {
        case KeyState::None: return QStringLiteral("none");
        case KeyState::Animated: return QStringLiteral("animated");
        case KeyState::Keyed: return QStringLiteral("keyed");
        case KeyState::Changed: return QStringLiteral("changed");
    }
    return {};
}

QString Inspector::targetNode() const {
    const Document& doc = session_->document();
    const QString current = session_->currentNode();
    if (!current.isEmpty() && doc.findNode(current.toStdString())) return current;
    const auto layers = highlightLayers(doc);
    return layers.empty() ? QString() : QString::fromStdString(layers.front());
}

std::vector<std::string> Inspector::shownNodes() const {
    std::vector<std::string> out;
    const Document& doc = session_->document();
    const QString target = targetNode();
    if (!target.isEmpty()) out.push_back(target.toStdString());
    for (const auto& extra : {outputSphere(doc), outputShading(doc)})
        if (extra && std::find(out.begin(), out.end(), *extra) == out.end()) out.push_back(*extra);
    return out;
}

QString Inspector::structureKey() const {
    QString key;
    const Document& doc = session_->document();
    for (const std::string& id : shownNodes()) {
        const Node* n = doc.findNode(id);
        key += QString::fromStdString(id + ":" + (n ? n->type : std::string()) + ";");
    }
    return key;
}

Inspector::KeyState Inspector::keyState(const std::string& node, const std::string& channel) const {
    if (session_->pendingValues().contains({node, channel})) return KeyState::Changed;
    const Curve* c = nullptr;
    try {
        c = session_->document().curve(node, channel);
    } catch (const InputError&) {
        return KeyState::None;
    }
    if (!c) return KeyState::None;
    return c->findKey(session_->currentFrame()) ? KeyState::Keyed : KeyState::Animated;
}

void Inspector::setChannelValue(const std::string& node, const std::string& channel, double value,
                                std::uint64_t interaction) {
    const Document& doc = session_->document();
    try {
        const Curve* c = doc.curve(node, channel);
        const QString text = c && c->findKey(session_->currentFrame())
                                 ? tr("Set key %1").arg(QString::fromStdString(channel))
                                 : tr("Set %1").arg(prettyName(doc.typeOf(node), splitChannel(channel).first));
        (void)session_->setChannelsAtFrame(text, node, {{channel, value}}, interaction);
    } catch (const InputError& e) {
        refresh();   // back to what the document holds
        emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
    }
}

void Inspector::toggleKey(const std::string& node, const std::vector<std::string>& channels) {
    bool anyChanged = false, allKeyed = true;
    for (const std::string& ch : channels) {
        const KeyState s = keyState(node, ch);
        anyChanged = anyChanged || s == KeyState::Changed;
        allKeyed = allKeyed && s == KeyState::Keyed;
    }
    const double frame = session_->currentFrame();
    const QString name = QString::fromStdString(splitChannel(channels.front()).first);
    try {
        if (anyChanged) {
            std::map<std::string, double> values;
            for (const std::string& ch : channels) {
                const auto it = session_->pendingValues().find({node, ch});
                if (it != session_->pendingValues().end()) values[ch] = it->second;
            }
            session_->clearPending();
            session_->edit(tr("Set key %1").arg(name), [&](Document& d) {
                for (const auto& [ch, v] : values) d.setKey(node, ch, frame, v);
                for (const std::string& ch : channels)
                    if (!values.contains(ch)) d.keyAtFrame(node, ch, frame);
            });
        } else if (allKeyed) {
            session_->edit(tr("Delete key %1").arg(name), [&](Document& d) {
                for (const std::string& ch : channels) {
                    Curve c = *d.curve(node, ch);
                    if (const auto k = c.findKey(frame)) c.removeKey(*k);
                    if (c.empty()) d.removeCurve(node, ch);
                    else d.setCurve(node, ch, c);
                }
            });
        } else {
            const EvalContext ctx = session_->evalContext();
            session_->edit(tr("Set key %1").arg(name), [&](Document& d) {
                const auto [param, index] = splitChannel(channels.front());
                if (index >= 0 && !d.param(node, param) && ctx.defaultOrigin) d.setParam(node, param, *ctx.defaultOrigin);
                for (const std::string& ch : channels) d.keyAtFrame(node, ch, frame);
            });
        }
    } catch (const InputError& e) {
        emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
    }
}

void Inspector::rebuild() {
    builtFor_ = structureKey();
    rows_.clear();
    if (QWidget* old = takeWidget()) {
        old->hide();
        old->setParent(nullptr);   // out of the widget tree at once; deleted when idle
        old->deleteLater();
    }
    body_ = new QWidget;
    auto* layout = new QVBoxLayout(body_);
    layout->setContentsMargins(6, 6, 6, 6);
    layout->setSpacing(8);
    const auto nodes = shownNodes();
    if (nodes.empty()) layout->addWidget(new QLabel(tr("Nothing to inspect: open a preset or add a layer.")));
    for (const std::string& id : nodes) {
        addSection(layout, id);
        const Node* n = session_->document().findNode(id);
        if (n && n->type == node_types::kHighlight) {
            auto* poses = new PosePanel(session_, id, body_);
            connect(poses, &PosePanel::statusMessage, this, &Inspector::statusMessage);
            layout->addWidget(poses);
        }
    }
    layout->addStretch(1);
    setWidget(body_);
    refresh();
}

void Inspector::addSection(QVBoxLayout* layout, const std::string& id) {
    const Document& doc = session_->document();
    const NodeType* type = doc.typeOf(id);
    if (!type) return;
    auto* title = new QLabel(QStringLiteral("<b>%1</b>  <span style='color:#9a9ca6'>%2</span>")
                                 .arg(QString::fromStdString(type->displayName), QString::fromStdString(id)));
    layout->addWidget(title);
    if (type->name == node_types::kHighlight) {
        // Where this layer's alpha, beta came from (set when it was made), else what a new
        // layer takes from it.
        QString note = session_->layerNote(QString::fromStdString(id));
        if (note.isEmpty()) note = tr("New layers (+ Layer) start from this layer's α, β; with no layer selected, "
                                      "from (1, 0, 1, 0): following the view.");
        auto* hint = new QLabel(note);
        hint->setObjectName(QStringLiteral("layerNote"));
        hint->setWordWrap(true);
        hint->setStyleSheet(QStringLiteral("color: #9a9ca6;"));
        layout->addWidget(hint);
    }
    auto* frame = new QFrame;
    frame->setFrameShape(QFrame::StyledPanel);
    auto* grid = new QGridLayout(frame);
    grid->setContentsMargins(6, 6, 6, 6);
    grid->setHorizontalSpacing(6);
    grid->setVerticalSpacing(4);
    grid->setColumnStretch(1, 1);
    layout->addWidget(frame);

    int row = 0;
    for (const ParamSpec& spec : type->params) {
        const std::string pname = spec.name;
        const QString objBase = QString::fromStdString(id + "." + pname);
        auto* label = new QLabel(prettyName(type, pname));
        label->setToolTip(QString::fromStdString(spec.description + (spec.unit.empty() ? "" : " (" + spec.unit + ")")));
        grid->addWidget(label, row, 0);
        Row r;
        r.node = id;

        auto makeKey = [&](std::vector<std::string> channels) {
            auto* key = new QToolButton;
            key->setObjectName(QStringLiteral("key_") + objBase);
            key->setAutoRaise(true);
            key->setFixedWidth(22);
            key->setFocusPolicy(Qt::NoFocus);   // Tab goes from value field to value field
            r.key = key;
            r.channels = channels;
            connect(key, &QToolButton::clicked, this, [this, id, channels] { toggleKey(id, channels); });
            grid->addWidget(key, row, 3);
        };

        if (spec.kind == ParamKind::Number) {
            const UiRange ur = sliderRange(spec);
            auto* slider = new QSlider(Qt::Horizontal);
            slider->setObjectName(QStringLiteral("slider_") + objBase);
            slider->setRange(0, kSliderSteps);
            slider->setMinimumWidth(40);
            slider->setFocusPolicy(Qt::ClickFocus);   // Tab skips to the spin box beside it
            auto* spin = new QDoubleSpinBox;
            spin->setObjectName(QStringLiteral("spin_") + objBase);
            spin->setRange(spec.min.value_or(-1e6), spec.max.value_or(1e6));
            spin->setDecimals(4);
            if (spec.unit == "deg") spin->setSuffix(QStringLiteral("°"));
            spin->setSingleStep((ur.hi - ur.lo) / 100.0);
            spin->setKeyboardTracking(false);
            spin->setMinimumWidth(72);
            spin->setMaximumWidth(90);
            grid->addWidget(slider, row, 1);
            grid->addWidget(spin, row, 2);
            makeKey({pname});
            auto interaction = std::make_shared<std::uint64_t>(0);
            connect(slider, &QSlider::sliderPressed, this, [this, interaction] { *interaction = session_->newInteraction(); });
            connect(slider, &QSlider::sliderReleased, this, [this, interaction] {
                *interaction = 0;
                session_->endInteraction();   // the preview refines now
            });
            connect(slider, &QSlider::valueChanged, this, [this, id, pname, ur, interaction](int v) {
                if (refreshing_) return;
                setChannelValue(id, pname, ur.lo + (ur.hi - ur.lo) * v / kSliderSteps, *interaction);
            });
            connect(spin, &QDoubleSpinBox::valueChanged, this, [this, id, pname](double v) {
                if (!refreshing_) setChannelValue(id, pname, v);
            });
            r.refresh = [this, id, pname, slider, spin, ur] {
                const auto it = session_->pendingValues().find({id, pname});
                const double v = it != session_->pendingValues().end()
                                     ? it->second
                                     : session_->document().channelValue(id, pname, session_->currentFrame());
                spin->setValue(v);
                const double t = (std::clamp(v, ur.lo, ur.hi) - ur.lo) / (ur.hi - ur.lo);
                slider->setValue(static_cast<int>(std::lround(t * kSliderSteps)));
            };
        } else if (spec.kind == ParamKind::Color || spec.kind == ParamKind::Vec3) {
            const bool colour = spec.kind == ParamKind::Color;
            const char* comps = colour ? "rgb" : "xyz";
            auto* box = new QWidget;
            auto* h = new QHBoxLayout(box);
            h->setContentsMargins(0, 0, 0, 0);
            h->setSpacing(3);
            QToolButton* swatch = nullptr;
            QCheckBox* fromMesh = nullptr;
            if (colour) {
                swatch = new QToolButton;
                swatch->setObjectName(QStringLiteral("swatch_") + objBase);
                swatch->setFixedSize(28, 20);
                swatch->setFocusPolicy(Qt::NoFocus);
                h->addWidget(swatch);
            }
            std::vector<QDoubleSpinBox*> spins;
            std::vector<std::string> channels;
            for (int k = 0; k < 3; ++k) {
                const std::string ch = pname + "." + comps[k];
                channels.push_back(ch);
                auto* s = new QDoubleSpinBox;
                s->setObjectName(QStringLiteral("spin_") + QString::fromStdString(id + "." + ch));
                s->setRange(spec.min.value_or(-1e6), spec.max.value_or(1e6));
                s->setDecimals(colour ? 3 : 4);
                s->setSingleStep(colour ? 0.02 : 0.01);
                s->setKeyboardTracking(false);
                s->setToolTip(QString(QChar::fromLatin1(comps[k])));
                s->setButtonSymbols(QAbstractSpinBox::NoButtons);
                s->setMinimumWidth(44);
                h->addWidget(s, 1);
                spins.push_back(s);
                connect(s, &QDoubleSpinBox::valueChanged, this, [this, id, ch](double v) {
                    if (!refreshing_) setChannelValue(id, ch, v);
                });
            }
            if (!colour && !spec.defaultValue) {
                fromMesh = new QCheckBox(tr("auto"));
                fromMesh->setObjectName(QStringLiteral("auto_") + objBase);
                fromMesh->setToolTip(tr("Use the centre of the mesh's (or hair sub-mesh's) bounding box"));
                h->addWidget(fromMesh);
                connect(fromMesh, &QCheckBox::toggled, this, [this, id, pname](bool on) {
                    if (refreshing_) return;
                    const EvalContext ctx = session_->evalContext();
                    try {
                        session_->edit(on ? tr("Centre from mesh") : tr("Set centre"), [&](Document& d) {
                            if (on) d.resetParam(id, pname);
                            else d.setParam(id, pname, ctx.defaultOrigin.value_or(glm::dvec3(0.0)));
                        });
                    } catch (const InputError& e) {
                        emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
                        refresh();
                    }
                });
            }
            if (swatch) {
                connect(swatch, &QToolButton::clicked, this, [this, id, pname, channels] {
                    const double f = session_->currentFrame();
                    const Document& d = session_->document();
                    const glm::dvec3 cur{d.channelValue(id, channels[0], f), d.channelValue(id, channels[1], f),
                                         d.channelValue(id, channels[2], f)};
                    const QColor picked = QColorDialog::getColor(displayColour(cur), this, tr("Colour"));
                    if (!picked.isValid()) return;
                    const double lin[3] = {srgbDecode(picked.redF()), srgbDecode(picked.greenF()), srgbDecode(picked.blueF())};
                    const std::uint64_t in = session_->newInteraction();
                    for (int k = 0; k < 3; ++k) setChannelValue(id, channels[static_cast<std::size_t>(k)], lin[k], in);
                    session_->endInteraction();   // one step, not a drag
                });
            }
            grid->addWidget(box, row, 1, 1, 2);
            makeKey(channels);
            r.refresh = [this, id, pname, spins, channels, swatch, fromMesh] {
                const Document& d = session_->document();
                const bool unset = fromMesh && !d.param(id, pname);
                glm::dvec3 v(0.0);
                if (unset) {
                    try {
                        const Evaluated ev = session_->evaluateNow();
                        v = ev.sphereNode == id ? ev.sphere.origin
                                                : session_->evalContext().defaultOrigin.value_or(glm::dvec3(0.0));
                    } catch (const std::exception&) {
                        v = session_->evalContext().defaultOrigin.value_or(glm::dvec3(0.0));
                    }
                } else {
                    for (int k = 0; k < 3; ++k) {
                        const auto& ch = channels[static_cast<std::size_t>(k)];
                        const auto it = session_->pendingValues().find({id, ch});
                        v[k] = it != session_->pendingValues().end() ? it->second
                                                                      : d.channelValue(id, ch, session_->currentFrame());
                    }
                }
                for (int k = 0; k < 3; ++k) {
                    spins[static_cast<std::size_t>(k)]->setValue(v[k]);
                    spins[static_cast<std::size_t>(k)]->setEnabled(!unset);
                }
                if (fromMesh) fromMesh->setChecked(unset);
                if (swatch)
                    swatch->setStyleSheet(QStringLiteral("background: %1; border: 1px solid #111;")
                                              .arg(displayColour(v).name()));
            };
        } else if (spec.kind == ParamKind::Choice) {
            auto* combo = new QComboBox;
            combo->setObjectName(QStringLiteral("choice_") + objBase);
            for (const std::string& c : spec.choices) combo->addItem(QString::fromStdString(c));
            grid->addWidget(combo, row, 1, 1, 2);
            connect(combo, &QComboBox::currentTextChanged, this, [this, id, pname, type](const QString& t) {
                if (refreshing_) return;
                try {
                    session_->edit(tr("Set %1").arg(prettyName(type, pname)),
                                   [&](Document& d) { d.setParam(id, pname, t.toStdString()); });
                } catch (const InputError& e) {
                    emit statusMessage(QString::fromStdString(e.diagnostics().front().format()));
                }
            });
            r.refresh = [this, id, pname, combo] {
                const auto v = session_->document().param(id, pname);
                if (v) combo->setCurrentText(QString::fromStdString(std::get<std::string>(*v)));
            };
        } else {   // Shape: edited in the UV canvas
            auto* info = new QLabel;
            info->setObjectName(QStringLiteral("shape_") + objBase);
            info->setWordWrap(true);   // in an inspector narrower than its one line
            info->setToolTip(tr("The shape: draw and edit it in the UV canvas"));
            grid->addWidget(info, row, 1, 1, 2);
            r.refresh = [this, id, pname, info] {
                const auto v = session_->document().param(id, pname);
                const glint::Shape s = v ? std::get<glint::Shape>(*v) : glint::Shape{};
                std::size_t points = 0;
                for (const Outline& o : s.outlines) points += o.points.size();
                info->setText(tr("%1 outline(s), %2 points (UV canvas)")
                                  .arg(s.outlines.size())
                                  .arg(points));
            };
        }
        rows_.push_back(std::move(r));
        ++row;
    }
}

void Inspector::refresh() {
    if (structureKey() != builtFor_) {
        rebuild();
        return;
    }
    refreshing_ = true;
    for (Row& r : rows_) {
        try {
            if (r.refresh) r.refresh();
        } catch (const std::exception&) {
        }
        if (r.key) {
            // The row's state: changed beats keyed beats animated.
            KeyState s = KeyState::None;
            bool allKeyed = true;
            for (const std::string& ch : r.channels) {
                const KeyState c = keyState(r.node, ch);
                if (c == KeyState::Changed) s = KeyState::Changed;
                else if (c != KeyState::None && s == KeyState::None) s = KeyState::Animated;
                allKeyed = allKeyed && c == KeyState::Keyed;
            }
            if (s != KeyState::Changed && allKeyed) s = KeyState::Keyed;
            setKeyButton(r.key, s);
        }
    }
    refreshing_ = false;
}

}  // namespace glint::ui
