if(NOT PNG_FOUND)
  message(FATAL_ERROR "libpng not found: run scripts/install-deps.sh (Debian libpng-dev)")
endif()
reeb_add_module(render DEPENDS mesh PRIVATE_LIBS PNG::PNG)
