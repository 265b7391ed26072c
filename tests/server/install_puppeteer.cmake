# Installs puppeteer-core (no browser download) under PREFIX for the browser test, once.
# A failure is not this test's: the browser test then reports itself skipped.
if(EXISTS "${PREFIX}/node_modules/puppeteer-core/package.json")
  return()
endif()
if(NOT NPM)
  message(STATUS "npm not found: the browser test will be skipped")
  return()
endif()
file(MAKE_DIRECTORY "${PREFIX}")
# Pinned: puppeteer-core 25 and later need Node.js 22.12 and are ES modules only, which
# Debian 12's Node.js 18 cannot load with require(); 24.43.1 needs Node.js 18 and drives
# Debian's Chromium (the version the browser tests were last run with).
execute_process(COMMAND "${NPM}" install --prefix "${PREFIX}" --no-audit --no-fund puppeteer-core@24.43.1
                RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(STATUS "npm install puppeteer-core failed (${result}): the browser test will be skipped")
endif()
