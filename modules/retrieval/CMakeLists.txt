if(NOT TARGET SQLite::SQLite3)
  message(FATAL_ERROR "SQLite3 not found: run scripts/install-deps.sh (Debian libsqlite3-dev)")
endif()
reeb_add_module(retrieval DEPENDS mesh geodesics morse reebgraph PRIVATE_LIBS SQLite::SQLite3)
