// Entry point of the desktop application; the window lives in ui/ (issue 3).
#include <QApplication>
#include <QLabel>

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QLabel label("RheoShape: the window is being built (issue 3).");
  label.show();
  return app.exec();
}
