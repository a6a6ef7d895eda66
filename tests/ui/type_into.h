#pragma once
// Enters text into a field as a user does: focus, select what is there, type, press Return.
#include <QString>
#include <QtTest>

template <class Field>  // a spin box or a line edit
void typeInto(Field* field, const QString& text) {
  field->setFocus();
  field->selectAll();
  QTest::keyClicks(field, text);
  QTest::keyClick(field, Qt::Key_Return);
}
