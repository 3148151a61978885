# scstudio_render: the OpenGL 3.3 renderer (meshes, overlays; Qt Gui/OpenGL, no widgets).
# It arrives in a later issue. Until then this is an INTERFACE target with no sources, so that
# ui/ can already depend on it and the layering (ui -> render -> core) is fixed in the build.
add_library(scstudio_render INTERFACE)
target_link_libraries(scstudio_render INTERFACE scstudio_core Qt6::Gui Qt6::OpenGL)
