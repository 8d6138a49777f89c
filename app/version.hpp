#pragma once
// What --version prints and summary.json records: the project version and the git commit it was
// built from ("unknown" outside a git checkout; "-dirty" with uncommitted changes).
namespace hfc::app {

const char* version();
const char* git_commit();

}  // namespace hfc::app
