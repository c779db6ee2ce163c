# A project outside the acsroute tree that uses the installed package (scripts/check-install.sh):
#   cmake -S tests/consumer -B <dir> -DCMAKE_PREFIX_PATH=<acsroute install prefix>
cmake_minimum_required(VERSION 3.25)
project(acsroute_consumer LANGUAGES CXX)

find_package(acsroute 0.1 REQUIRED)

add_executable(acsroute_consumer main.cpp)
target_link_libraries(acsroute_consumer PRIVATE acsroute::acsroute)
