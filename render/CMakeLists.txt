# scstudio_render: the OpenGL 3.3 renderer (meshes, overlays; Qt Gui/OpenGL, no widgets).
# Qt6::Widgets is deliberately not linked: a widget include here does not build.
file(GLOB SCS_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(scstudio_render STATIC ${SCS_RENDER_SOURCES})
target_include_directories(scstudio_render PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(scstudio_render PRIVATE QT_NO_KEYWORDS)
target_link_libraries(scstudio_render PUBLIC scstudio_core Qt6::Gui Qt6::OpenGL
                      PRIVATE scs_options Threads::Threads)
