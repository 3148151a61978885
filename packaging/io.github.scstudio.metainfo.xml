<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.scstudio</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>BSD-3-Clause</project_license>
  <name>Shared Control Studio</name>
  <summary>Run shared-control user studies on simulated robot arms</summary>
  <description>
    <p>
      Shared Control Studio lets assistive-robotics labs run user studies on shared control.
      A participant drives a simulated robot arm with a gamepad or the keyboard while the
      computer helps, and the application records everything the study needs.
    </p>
    <ul>
      <li>Shared Control Templates written and debugged in YAML inside the application</li>
      <li>Adaptive arbitration between the user and the autonomy</li>
      <li>Adaptive degree-of-freedom control with classic and adaptive mode mappings</li>
      <li>Robots loaded from URDF, simulated with a fixed-step physics loop</li>
      <li>Deterministic, headless batch runs for tests and experiments</li>
    </ul>
  </description>
  <launchable type="desktop-id">scstudio.desktop</launchable>
  <provides>
    <binary>scstudio</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>Robotics</category>
  </categories>
  <keywords>
    <keyword>robot</keyword>
    <keyword>shared control</keyword>
    <keyword>teleoperation</keyword>
    <keyword>assistive robotics</keyword>
    <keyword>user study</keyword>
  </keywords>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-13" type="development">
      <description>
        <p>First version: main window, robot loading from URDF, headless subcommands.</p>
      </description>
    </release>
  </releases>
</component>
