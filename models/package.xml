<?xml version="1.0"?>
<!-- Makes models/ a package for Drake's PackageMap: the model files name each other, and
     drake_catch names them, as package://drake_catch_models/<file>. -->
<package format="2">
  <name>drake_catch_models</name>
  <version>0.13.0</version>
  <description>drake-catch's robot, basket, cell and thrown-object models and network weights.</description>
  <maintainer email="drake-catch@example.org">drake-catch</maintainer>
  <license>BSD-3-Clause</license>
</package>
