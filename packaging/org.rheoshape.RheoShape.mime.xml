<?xml version="1.0" encoding="UTF-8"?>
<!-- shared-mime-info definition of RheoShape's scenario files (docs/scenario-format.md). -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-rheoshape-scenario">
    <comment>RheoShape scenario</comment>
    <!-- A scenario is JSON: viewers and editors for JSON still offer to open it. -->
    <sub-class-of type="application/json"/>
    <icon name="org.rheoshape.RheoShape"/>
    <glob pattern="*.rheoshape.json" weight="60"/>
    <!-- A file name matched by a single glob is never sniffed (GLib and Qt both stop there), so a
         scenario named *.json would be plain JSON. Claiming *.json with the weight of application/json's
         own glob makes the two conflict, and then the content decides: the magic below picks this type,
         every other JSON file stays application/json (checked with GIO and QMimeDatabase). -->
    <glob pattern="*.json" weight="50"/>
    <!-- The "format" member near the top of the file. Writers space it differently, so the usual
         spellings are listed; matches at the same level are alternatives. -->
    <magic priority="60">
      <match type="string" value="&quot;format&quot;: &quot;rheoshape-scenario&quot;" offset="0:4096"/>
      <match type="string" value="&quot;format&quot;:&quot;rheoshape-scenario&quot;" offset="0:4096"/>
      <match type="string" value="&quot;format&quot; : &quot;rheoshape-scenario&quot;" offset="0:4096"/>
    </magic>
  </mime-type>
</mime-info>
