<?xml version="1.0" encoding="UTF-8"?>
<!-- Glint presets are JSON files whose "format" is "glint-preset" (docs/presets.md).
     They keep the .json extension, so the type is recognised by its content: a
     sub-class of application/json that a file manager opens with Glint Studio. -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-glint-preset">
    <comment>Glint highlight preset</comment>
    <sub-class-of type="application/json"/>
    <generic-icon name="glint-studio"/>
    <magic priority="80">
      <match type="string" value="&quot;glint-preset&quot;" offset="0:512"/>
    </magic>
    <glob pattern="*.glint.json" weight="60"/>
  </mime-type>
</mime-info>
