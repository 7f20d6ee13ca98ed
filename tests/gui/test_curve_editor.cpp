// placeholder
#include <QTest>
class TestCurveEditor : public QObject { Q_OBJECT };
QTEST_MAIN(TestCurveEditor)
#include "test_curve_editor.moc"
