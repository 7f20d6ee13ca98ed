#pragma once
// For leak checking (the ASan + UBSan test pass): Mesa unloads its GL driver when the X
// display closes, after which LeakSanitizer can no longer name the driver's own
// allocations ("<unknown module>") and its suppressions can't match them. Call this while
// the driver is still loaded (before QApplication goes away) to keep the driver and the
// libraries it loaded mapped until the process ends. Does nothing else.

namespace glint::ui {

void keepGlDriversLoaded();

}  // namespace glint::ui
