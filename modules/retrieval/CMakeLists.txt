if(NOT TARGET SQLite::SQLite3)
  message(FATAL_ERROR "SQLite3 not found: run scripts/install-deps.sh (Debian libsqlite3-dev)")
endif()
reeb_add_module(retrieval DEPENDS mesh PRIVATE_LIBS SQLite::SQLite3)
