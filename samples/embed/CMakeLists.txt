add_executable(gloam_embed main.cpp)
target_link_libraries(gloam_embed PRIVATE gloam)
