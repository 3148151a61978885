# scstudio_ui: the only widget layer (main window, docks, later editor/wizard/plots).
file(GLOB SCS_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(scstudio_ui STATIC ${SCS_UI_SOURCES})
set_target_properties(scstudio_ui PROPERTIES AUTOMOC ON)
target_include_directories(scstudio_ui PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(scstudio_ui PRIVATE SCS_VERSION="${PROJECT_VERSION}"
                                               QT_NO_KEYWORDS QT_NO_CAST_FROM_ASCII)
# Public headers expose QMainWindow and core types, so Widgets and core are PUBLIC.
target_link_libraries(scstudio_ui
  PUBLIC scstudio_core scstudio_render Qt6::Widgets Qt6::Gui Qt6::OpenGLWidgets Qt6::Charts
         Qt6::Svg
  PRIVATE scs_options)

# The participant's screen and questionnaires in other languages: lrelease turns each .ts
# into a .qm at build time, embedded under :/i18n (ui/translations.h installs one). Only the
# participant-facing files are translated (the experimenter's console stays English): the
# questionnaire forms and every ui/participant_*. `ninja update_translations` runs lupdate
# over them to refresh the .ts files.
file(GLOB SCS_PARTICIPANT_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/participant_*.h ${CMAKE_CURRENT_SOURCE_DIR}/participant_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/questionnaire_*.h ${CMAKE_CURRENT_SOURCE_DIR}/questionnaire_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/tlx_scale.* ${CMAKE_CURRENT_SOURCE_DIR}/likert_row.*)
qt_add_translations(scstudio_ui TS_FILES ${CMAKE_SOURCE_DIR}/translations/scstudio_de.ts
                    SOURCES ${SCS_PARTICIPANT_SOURCES} RESOURCE_PREFIX /i18n
                    LUPDATE_OPTIONS -no-obsolete -locations none)
