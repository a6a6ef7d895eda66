# The Qt Widgets front end (issue 3). Owned by the UI work; links rheoshape_core.
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)
file(GLOB RHEO_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(rheoshape_ui STATIC ${RHEO_UI_SOURCES})
target_include_directories(rheoshape_ui PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rheoshape_ui PUBLIC rheoshape_core Qt6::Widgets Qt6::Charts Qt6::Svg Qt6::SvgWidgets)
# The application icon (also installed for the desktop file, packaging/), as :/icons/rheoshape.svg.
qt_add_resources(rheoshape_ui "icons" PREFIX "/" BASE ${CMAKE_SOURCE_DIR}/resources
  FILES ${CMAKE_SOURCE_DIR}/resources/icons/rheoshape.svg)
# The last place the Examples menu looks for the bundled scenarios: the source tree (a build that
# was not installed). Before it: $RHEOSHAPE_SCENARIO_DIR, then <exe>/../share/rheoshape/scenarios.
target_compile_definitions(rheoshape_ui PRIVATE
  RHEOSHAPE_SOURCE_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/resources/scenarios"
  QT_NO_CAST_FROM_BYTEARRAY QT_NO_URL_CAST_FROM_STRING QT_NO_NARROWING_CONVERSIONS_IN_CONNECT)
rheoshape_warnings(rheoshape_ui)
# Qt's headers took 3-5 s of each of the 30 translation units' compile; parsed once here (tests/CMakeLists.txt
# says more, and how to build without).
target_precompile_headers(rheoshape_ui PRIVATE
  <QApplication> <QColor> <QComboBox> <QDir> <QFileInfo> <QFormLayout> <QGroupBox> <QHBoxLayout> <QLabel>
  <QPainter> <QPointF> <QPushButton> <QSaveFile> <QSettings> <QSpinBox> <QString> <QStringList> <QTimer>
  <QVBoxLayout> <QVector> <QWidget> <Eigen/Core> <memory> <string> <vector>)
