//! A screen of the program rendered without a window, to PNG: the pictures of `javelin shot`, for a library
//! user (a report, a web page, a test of one's own models). The screens themselves are not the library's
//! interface; this is their one door.
